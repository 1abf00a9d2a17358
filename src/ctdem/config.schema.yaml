$schema: "https://json-schema.org/draft/2020-12/schema"
title: ctdem configuration
description: >
  One file for the whole pipeline. Every key has a description, a default and bounds;
  unknown keys are rejected. Lengths are in the unit their name says (_mm), everything
  else SI. Each stage owns one section.
type: object
additionalProperties: false
properties:
  sample:
    description: >
      Path of the sample description YAML (image, pixel size, source, licence) that `ctdem
      report --config` shows on its inputs page; the workflow reads the samples sheet
      (samples) instead.
    type: string
    default: data/sample/sample.yaml
  samples:
    description: >
      The samples sheet the workflow runs on, relative to its working directory: a TSV with
      one row per CT slice or slice of a stack (sample, image, pixel_size_mm, source,
      licence; optional slice, series, pixel_size_is_assumption, note; columns in
      workflow/schemas/samples.schema.yaml and below). Every sample gets its own
      results/<sample>/ and report; results/size_effect.csv pools the samples of a series.
    type: string
    default: config/samples.tsv
  results_dir:
    description: Folder the workflow writes its results under.
    type: string
    default: results

  sweep:
    description: >
      A sweep, diameters x replicates x presets x material sets (ctdem.sweep): each specimen
      of each sample is cut once and simulated at every point, a combination of a preset and
      a material set, under results/<sample>/<point>/<specimen>/ with the point named by its
      values (preset~fast_material~weak, Snakemake's Paramspace), so sweeps never overwrite
      each other and a rerun skips what is done. Neither presets nor material_sets - no
      points: the configured dem and material, under results/<sample>/<specimen>/.
    type: object
    additionalProperties: false
    default: {}
    properties:
      diameters_mm:
        description: Disc diameters of the sweep; null - specimen.diameters_mm.
        type: [array, "null"]
        minItems: 1
        items: {type: number, exclusiveMinimum: 0}
        default: null
      replicates:
        description: Replicates per diameter (one integer, or one per diameter), as specimen.replicates; null - specimen.replicates.
        type: [integer, array, "null"]
        minimum: 1
        items: {type: integer, minimum: 1}
        default: null
      presets:
        description: >
          The numerical presets swept (dem.preset; none - the configured dem keys); null -
          not swept.
        type: [array, "null"]
        minItems: 1
        uniqueItems: true
        items: {type: string, enum: [none, fast, balanced, accurate]}
        default: null
      material_sets:
        description: >
          The material sets swept, by name (letters, digits, _ . -): each a mapping of
          material keys over the configured material ({} - the material as configured),
          e.g. {paper: {}, weak-itz: {itz_T_MPa: 10}}; null - not swept.
        type: [object, "null"]
        minProperties: 1
        propertyNames: {pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"}
        additionalProperties: {type: object}
        default: null
      max_simulations:
        description: >
          Largest number of simulations, samples x specimens x points; a larger sweep is
          refused before anything runs (a typo in a list must not flood a cluster).
        type: integer
        minimum: 1
        default: 1000

  segment:
    description: Stage 1, CT slice to phase map (ctdem.segment).
    type: object
    additionalProperties: false
    default: {}
    properties:
      roi:
        description: >
          Specimen region. auto - dark regions (below the void|matrix threshold: the given
          one of thresholds, else the histogram's) and regions of grey exactly 0 (when 0 is
          the slice's darkest level) of at least outside_min_diameter_mm are outside (air
          around a cylinder, rebar holes); circle - roi_circle_mm; mask - roi_mask image;
          none - the whole image. Outside is labelled 255.
        type: string
        enum: [auto, circle, mask, none]
        default: auto
      roi_circle_mm:
        description: Specimen disc [x_mm, y_mm, radius_mm], x right and y up from the image's lower-left corner (roi = circle).
        type: [array, "null"]
        items: {type: number, minimum: 0}
        minItems: 3
        maxItems: 3
        default: null
      roi_mask:
        description: Image of the same size as the slice, non-zero inside the specimen (roi = mask).
        type: [string, "null"]
        default: null
      outside_min_diameter_mm:
        description: Dark regions (and regions of grey exactly 0) of at least this equivalent diameter are outside the specimen, not voids (roi = auto); lower it for a smaller rebar hole.
        type: number
        exclusiveMinimum: 0
        maximum: 10000
        default: 15.0
      denoise:
        description: Denoising filter (median is edge-preserving and fast; see ctdem.segment.filters).
        type: string
        enum: [median, gaussian, bilateral, none]
        default: median
      denoise_size_px:
        description: Width of the denoising filter in pixels (odd).
        type: integer
        minimum: 1
        maximum: 15
        default: 3
      bias_correction:
        description: Smooth brightness trend fitted on the matrix and subtracted (beam hardening - radial; drift - planar).
        type: string
        enum: [radial, planar, none]
        default: radial
      bias_degree:
        description: Degree of the radial bias polynomial in the distance to its centre.
        type: integer
        minimum: 1
        maximum: 8
        default: 4
      bias_centre_mm:
        description: Centre [x_mm, y_mm] of the radial bias; null fits it (stationary point of a quadratic trend).
        type: [array, "null"]
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: null
      threshold_method:
        description: >
          otsu_midpoint - three-class Otsu, each threshold then moved to the midpoint of the
          modes of the two classes it separates (the half-height of a blurred edge); otsu - plain.
        type: string
        enum: [otsu_midpoint, otsu]
        default: otsu_midpoint
      thresholds:
        description: Given thresholds [void|matrix, matrix|aggregate] in grey values of the bias-corrected image (the input's scale); null computes them. With roi auto, the outside is what is darker than the void|matrix one (or exactly 0) over at least outside_min_diameter_mm, as with computed thresholds.
        type: [array, "null"]
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: null
      histogram_bins:
        description: Histogram bins for the thresholds (16-bit data is binned, not used at full depth).
        type: integer
        minimum: 16
        maximum: 65536
        default: 256
      opening_radius_mm:
        description: Radius of the disc each phase mask is opened with (removes speckle and thin bridges); 0 skips.
        type: number
        minimum: 0
        maximum: 10
        default: 0.2
      split_touching:
        description: Split touching aggregates by a distance-transform watershed.
        type: boolean
        default: true
      split_depth_mm:
        description: A neck at least this much narrower (distance-transform height) than both grains it joins is cut.
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.3
      min_aggregate_diameter_mm:
        description: Aggregates of a smaller equivalent diameter belong to the matrix (the paper - 2 mm).
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 2.0
      min_void_diameter_mm:
        description: Voids of a smaller equivalent diameter belong to the matrix (the paper - 1 mm).
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 1.0
      method:
        description: >
          How pixels are classified. threshold - the grey-level thresholds above (aggregates
          brighter than the paste); trained - a random forest on multi-scale intensity, edge
          and texture features, trained from a sparse strokes image (strokes) or read from a
          saved model (model), for aggregates that differ from the paste in texture only
          (ctdem.segment.trained). A label image (labels) replaces both. ctdem's cleaning
          (opening, minimum sizes, grain split) follows every method.
        type: string
        enum: [threshold, trained]
        default: threshold
      phases:
        description: >
          void_matrix_aggregate - three phases; void_matrix - voids and solid, the solid all
          matrix and no aggregates (a mortar model, or a scan whose grains cannot be told apart).
        type: string
        enum: [void_matrix_aggregate, void_matrix]
        default: void_matrix_aggregate
      labels:
        description: >
          A label image made elsewhere (ilastik, Fiji's Weka, Dragonfly, a neural network):
          integer TIFF/PNG (8/16-bit; a stack is read at the image's slice) of the slice's size,
          its values mapped to phases by label_map; null segments the image itself.
        type: [string, "null"]
        default: null
      label_map:
        description: >
          Values of the label image and the phase each stands for, as value:phase pairs
          (phases void, matrix, aggregate, outside); every value present must be mapped.
        type: string
        pattern: "^ *[0-9]+ *: *(void|matrix|aggregate|outside) *( *, *[0-9]+ *: *(void|matrix|aggregate|outside) *)*$"
        default: "0:void,1:matrix,2:aggregate,255:outside"
      strokes:
        description: >
          Sparse strokes image for method trained (integer TIFF/PNG of the slice's size, 0
          where nothing is drawn, the stroke values mapped by stroke_map); at least two phases
          must be drawn.
        type: [string, "null"]
        default: null
      stroke_map:
        description: Values of the strokes image and the phase each stands for (0 is never a stroke).
        type: string
        pattern: "^ *[0-9]+ *: *(void|matrix|aggregate|outside) *( *, *[0-9]+ *: *(void|matrix|aggregate|outside) *)*$"
        default: "1:void,2:matrix,3:aggregate,4:outside"
      strokes_slice:
        description: >
          The slice of the stack the strokes are drawn on (method trained): the model is
          trained on it once and segments every slice asked for; null - the slice segmented
          (--slice), or the first of --slices.
        type: [integer, "null"]
        minimum: 0
        default: null
      model:
        description: >
          A model saved by an earlier trained segmentation (segment/model.joblib), used
          instead of strokes to segment another slice of the same scan (same pixel size).
        type: [string, "null"]
        default: null
      trained:
        description: The features and the random forest of method trained (ctdem.segment.trained).
        type: object
        additionalProperties: false
        default: {}
        properties:
          sigma_min_px:
            description: Smallest Gaussian scale of the features, in pixels.
            type: number
            exclusiveMinimum: 0
            maximum: 100
            default: 1.0
          sigma_max_px:
            description: Largest Gaussian scale of the features, in pixels (scales double up to it).
            type: number
            exclusiveMinimum: 0
            maximum: 200
            default: 8.0
          energy_px:
            description: Gaussian sigma, in pixels, over which the magnitudes of the edge and texture features are averaged (local texture energy); 0 leaves them out.
            type: number
            minimum: 0
            maximum: 50
            default: 2.0
          n_estimators:
            description: Trees of the random forest.
            type: integer
            minimum: 1
            maximum: 1000
            default: 50
          max_depth:
            description: Depth limit of each tree.
            type: integer
            minimum: 1
            maximum: 100
            default: 12
          max_samples:
            description: Stroke pixels drawn per tree (bootstrap sample), at most; fewer strokes use them all.
            type: integer
            minimum: 100
            maximum: 10000000
            default: 20000
          smoothing_px:
            description: Gaussian sigma, in pixels, of the smoothing of the class probabilities before each pixel takes the likeliest class; 0 skips.
            type: number
            minimum: 0
            maximum: 50
            default: 2.0
          seed:
            description: Seed of the random forest (the same seed and strokes give the same model and phase map).
            type: integer
            minimum: 0
            default: 0

  pack:
    description: Stage 2, phase map (or a random grading) to a packing of spheres (ctdem.pack).
    type: object
    additionalProperties: false
    default: {}
    properties:
      seed:
        description: Seed of the random radii; the same seed gives the same packing.
        type: integer
        minimum: 0
        default: 0
      matrix_grading:
        description: >
          Sieve curve of the matrix spheres, one class per item; percent = share of the
          solid area, linear in d inside a class; the percents must sum to 100.
          Default the paper's 0.35-2 mm cement matrix (a linear sieve curve).
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [d_min_mm, d_max_mm, percent]
          properties:
            d_min_mm: {type: number, exclusiveMinimum: 0, description: Smallest diameter of the class.}
            d_max_mm: {type: number, exclusiveMinimum: 0, description: Largest diameter of the class.}
            percent: {type: number, minimum: 0, maximum: 100, description: Share of the solid area.}
        default:
          - {d_min_mm: 0.35, d_max_mm: 0.5, percent: 9.1}
          - {d_min_mm: 0.5, d_max_mm: 1.0, percent: 30.3}
          - {d_min_mm: 1.0, d_max_mm: 2.0, percent: 60.6}
      cluster_sphere_diameter_mm:
        description: Diameter of the spheres that make up an aggregate cluster.
        type: number
        exclusiveMinimum: 0
        maximum: 20
        default: 1.0
      mass_rule:
        description: >
          Cluster mass and inertia; union = the union of the member spheres integrated
          numerically (overlaps counted once); yade_sum = sum of members with the parallel
          axis term, as YADE's clumps.
        type: string
        enum: [union, yade_sum]
        default: union
      union_resolution:
        description: Grid spacing of the union integration, as a fraction of the member radius.
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.05
      density_kg_m3:
        description: Density of every sphere (3-D spheres, m = rho 4/3 pi r^3).
        type: number
        exclusiveMinimum: 0
        default: 2600
      thickness_mm:
        description: >
          Out-of-plane length L of the model (sigma = 2P/(pi D L); under the paper's bond
          capacity every stress and E scale as 1/L): one fixed length for every resolution, by default the diameter of the paper's
          aggregate spheres (its L is "one row of aggregate and mortar particles"); a fixed L
          keeps sigma_max where P_max stays when d_min changes, as the paper found. null - the
          mean diameter of the free spheres (with pack.graded, of those in the fine band), which
          moves sigma_max with d_min (BENCHMARKS.md, paper: 2.17 MPa at d_min 0.35 mm, 3.91 at
          0.10 mm, P_max +8 %).
        type: [number, "null"]
        exclusiveMinimum: 0
        default: 1.0
      bond_tolerance:
        description: >
          Two spheres count as a contact (coordination, and the hint stored for the solver's
          bonds) when their centre distance is below (1 + bond_tolerance)(r_i + r_j).
        type: number
        minimum: 0
        maximum: 1
        default: 0.16
      boundary_tolerance_mm:
        description: How far a matrix sphere may cross an aggregate, void or outside boundary.
        type: number
        minimum: 0
        maximum: 1
        default: 0.05
      graded:
        description: >
          Graded resolution: the fine grading only in a vertical band along the loading axis,
          where the crack runs, a coarser one outside (fewer spheres). Applies to the matrix
          grading (CT) and to the random grading (--random).
        type: object
        additionalProperties: false
        default: {}
        properties:
          band_width_mm:
            description: >
              Width w of the central vertical band |x - x_c| < w/2 packed with the full
              grading; null = off (the packing is exactly the ungraded one).
            type: [number, "null"]
            exclusiveMinimum: 0
            default: null
          outside_d_min_mm:
            description: >
              Outside the band, the grading without its diameters below this one: classes
              wholly below dropped, a straddling class starts here (same share), shares
              renormalised to 100 %.
            type: number
            exclusiveMinimum: 0
            maximum: 100
            default: 0.7
          center_x_mm:
            description: >
              x of the band's centre in the packing's coordinates; null = the disc centre the
              cut uses by default (specimen.center_mm[0] when set, else the field centre) for
              a phase map, 0 for --random.
            type: [number, "null"]
            minimum: -10000
            maximum: 10000
            default: null
      random:
        description: Random 3-phase mesostructure (paper Sect. 8), used by `ctdem pack --random`.
        type: object
        additionalProperties: false
        default: {}
        properties:
          shape:
            description: Domain filled, a disc of the given diameter or a rectangle.
            type: string
            enum: [disc, rectangle]
            default: disc
          height_mm:
            description: Height of the rectangle (shape rectangle only).
            type: number
            exclusiveMinimum: 0
            default: 100
          aggregate_min_diameter_mm:
            description: Spheres of this diameter and more are aggregates (ITZ contacts).
            type: number
            exclusiveMinimum: 0
            default: 2.0
          bond_tolerance:
            description: >
              pack.bond_tolerance for the random mesostructure, whose small spheres around
              large aggregates touch more neighbours (0.10 gives the paper's coordination).
            type: number
            minimum: 0
            maximum: 1
            default: 0.10
          grading:
            description: >
              Sieve curve of all spheres (area shares, linear in d inside a class). Default:
              the paper's classes, 50 % aggregates 2-12 mm, with the fine class cut to 0.2 %
              so that the packing has the paper's sphere counts (the paper's literal 20 % in
              0.1-0.125 mm would need about 6 times as many spheres; see README).
            type: array
            minItems: 1
            items:
              type: object
              additionalProperties: false
              required: [d_min_mm, d_max_mm, percent]
              properties:
                d_min_mm: {type: number, exclusiveMinimum: 0, description: Smallest diameter of the class.}
                d_max_mm: {type: number, exclusiveMinimum: 0, description: Largest diameter of the class.}
                percent: {type: number, minimum: 0, maximum: 100, description: Share of the solid area.}
            default:
              - {d_min_mm: 0.1, d_max_mm: 0.125, percent: 0.2}
              - {d_min_mm: 0.125, d_max_mm: 2.0, percent: 49.8}
              - {d_min_mm: 2.0, d_max_mm: 12.0, percent: 50.0}

  specimen:
    description: Stage 3, discs cut from the assembly, loading bodies and CMOD gauge (ctdem.specimen).
    type: object
    additionalProperties: false
    default: {}
    properties:
      diameters_mm:
        description: Disc diameters cut from the one assembly, one specimen (and job) each.
        type: array
        minItems: 1
        items: {type: number, exclusiveMinimum: 0}
        default: [25, 35, 45]
      replicates:
        description: >
          Specimens per diameter (one integer, or one per entry of diameters_mm), one job
          each, named by what made them (D45_a060_s0: D, loading axis in degrees, pack seed;
          _c1 with replicate_centers_mm); 1 keeps one specimen D45 per diameter. Without
          replicate_angles_deg and replicate_centers_mm, replicate k is loaded along the
          diameter at k 180/n degrees from the slice's vertical (ctdem.specimen.replicates).
        type: [integer, array]
        minimum: 1
        items: {type: integer, minimum: 1}
        default: 1
      spares:
        description: >
          Spare specimens per diameter (the workflow's, ctdem.specimen.spares): a replicate
          the size-effect fit leaves out (not complete, not of report.fit_failure_modes, not
          quasi-static) is replaced by a spare loaded along the same axis at the same centre,
          cut from another matrix packed around the same grains (the first pack seed above
          every configured one not yet tested there), as a laboratory tests another disc when
          one does not split from its centre; a spare left out is replaced in turn, until
          the diameter's spares are spent. Every test stays in the tables, marked. A sweep's
          points test the same specimens and take no spares. 0 = none.
        type: integer
        minimum: 0
        default: 0
      replicate_angles_deg:
        description: >
          Loading axis of each replicate, counter-clockwise from the slice's vertical, in
          [0, 180) to 0.01 degree: the disc is cut at the same place and turned so that this
          diameter is loaded; null = k 180/n (or 0 with replicate_centers_mm or
          replicate_seeds).
        type: [array, "null"]
        items: {type: number, minimum: 0, exclusiveMaximum: 180}
        default: null
      replicate_seeds:
        description: >
          Pack seed of the assembly each replicate is cut from: another seed packs another
          matrix around the same grains (the workflow packs assembly_s<seed>.h5 for each seed
          other than pack.seed); null = pack.seed for every replicate; distinct = pack.seed + k
          for replicate k, a matrix of its own each (the angles then follow their rule, k
          180/n, unless replicate_angles_deg gives them).
        oneOf:
          - type: "null"
          - {type: string, enum: [distinct]}
          - type: array
            items: {type: integer, minimum: 0}
        default: null
      replicate_centers_mm:
        description: >
          Disc centre of each replicate, [x, y] in the assembly's coordinates, or auto: a
          square grid replicate_center_spacing_mm apart about the field's centre (centre
          first, then by distance), every disc inside the field; a replicate beyond those
          that fit is refused naming how many fit and where. null = one centre (center_mm).
        oneOf:
          - type: "null"
          - {type: string, enum: [auto]}
          - type: array
            items:
              type: array
              items: {type: number}
              minItems: 2
              maxItems: 2
        default: null
      replicate_center_spacing_mm:
        description: Spacing of the auto replicate centres; null = the largest grain's diameter d_max of the assembly.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
      center_mm:
        description: Centre of the discs in the assembly's coordinates; null = centre of the field.
        type: [array, "null"]
        items: {type: number}
        minItems: 2
        maxItems: 2
        default: null
      loading:
        description: >
          Loading bodies (ctdem.specimen.loading.LOADING_BODIES): rod = one stiff sphere top and
          bottom (the paper's CT series, Sect. 4); plates = rows of stiff spheres of width b
          (Sect. 8); jaws = the ISRM suggested method's curved jaws (radius 1.5 R, bearing on
          about 10 degrees of the disc), rows of stiff spheres on the jaw's arc; strips = bearing
          strips (EN 12390-6, ASTM C496), a soft layer of width strip_width_fraction D and
          thickness strip_thickness_fraction D bedded on the disc (each of its spheres lowered
          onto the surface by at most the thickness), as stiff as the matrix by default. strips
          is the default: it is the body that splits the sample's discs in the centre
          (BENCHMARKS.md, loading).
        type: string
        enum: [rod, plates, jaws, strips]
        default: strips
      rod_radius_mm:
        description: Radius of the rod sphere; null = 5 D (as the YADE reference, 0.25 m for D = 50 mm).
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
      plate_width_fraction:
        description: Plate width b as a fraction of D (the paper, b = D/6).
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.16666666666666666
      plate_sphere_diameter_mm:
        description: Diameter of the spheres that make up a plate.
        type: number
        exclusiveMinimum: 0
        default: 1.0
      jaw_radius_fraction:
        description: Jaws, radius of the jaw's inner surface over the disc radius R (ISRM suggested method, 1.5); the jaw touches the disc at its pole.
        type: number
        exclusiveMinimum: 1
        maximum: 100
        default: 1.5
      jaw_contact_deg:
        description: Jaws, the arc of the disc's circumference the jaw spans (ISRM suggested method, about 10 degrees); the row of spheres spans its chord 2 R sin(jaw_contact_deg / 2).
        type: number
        exclusiveMinimum: 0
        maximum: 180
        default: 10
      jaw_sphere_diameter_mm:
        description: Jaws, diameter of the spheres that make up a jaw; null = plate_sphere_diameter_mm.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
      strip_width_fraction:
        description: >
          Strips, the width b over D (0.25: the narrowest that split the sample's discs in the
          centre; ASTM C496 uses 1/6, EN 12390-6 1/15); at most 1, a strip no wider than the disc.
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.25
      strip_thickness_fraction:
        description: >
          Strips, the thickness t over D (EN 12390-6, 4 mm on 150 mm): the deepest hollow of the
          disc's surface the strip fills as it beds in.
        type: number
        exclusiveMinimum: 0
        maximum: 0.25
        default: 0.02666666666666667
      stiffness_factor:
        description: >
          E of the loading bodies over E of the matrix (stored for the solver); null = the body's
          own, 10 for rod, plates and jaws (steel-like), 1 for strips.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
      cmod_kind:
        description: CMOD gauge, areas = two 5 x 15 mm areas 40 mm apart (Sect. 4), spheres = two spheres 65 mm apart (Sect. 8); scaled down for small discs.
        type: string
        enum: [areas, spheres]
        default: areas
      cmod_gauge_mm:
        description: Distance between the gauge points; null = 40 mm (areas) or 65 mm (spheres).
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
      cmod_area_mm:
        description: Width (x) and height (y) of each gauge area (areas only), scaled with the gauge length.
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 2
        maxItems: 2
        default: [5, 15]
      cmod_max_fraction:
        description: The gauge length is at most this fraction of D (smaller discs get a scaled gauge).
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.8
      min_cluster_members:
        description: >
          Cluster fragments the cut leaves with fewer member spheres are dropped with their
          members (1 keeps all). Not turned into free spheres: members overlap by up to half
          their diameter and would make a stiff, strongly bonded knot; such a fragment is
          below the smallest aggregate and lies at the disc's edge (ctdem cut only).
        type: integer
        minimum: 1
        default: 5
      min_bonds:
        description: >
          After the cut, bodies (free spheres, clusters) with fewer bonds (pairs within the
          bond tolerance) to the rest are removed, repeatedly, and only the largest connected
          part is kept: a body on one bond is a hinge, an island flies off (0 keeps all;
          ctdem cut only).
        type: integer
        minimum: 0
        default: 2
      rod_seat_spheres:
        description: >
          Rod loading, ctdem cut only: the poles are trimmed (the sphere the rod touches
          removed, repeatedly, at most rod_seat_max_depth_mm deep) so that the rod sits on a
          firm sphere and bears on this many spheres after the least travel; 1 = no trimming.
        type: integer
        minimum: 1
        default: 3
      rod_seat_gap_mm:
        description: The pole trimming stops when the rod bears on rod_seat_spheres spheres within this travel.
        type: number
        minimum: 0
        default: 0.02
      rod_seat_max_depth_mm:
        description: How far the rod may sink into the cut disc through the pole trimming.
        type: number
        minimum: 0
        default: 1.0
      thickness_mm:
        description: Out-of-plane length L; null = the assembly's (for `ctdem import`, the mean sphere diameter).
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null

  material:
    description: Contact law parameters per phase (ctdem.dem); changing them never re-packs.
    type: object
    additionalProperties: false
    default: {}
    properties:
      stiffness_rule:
        description: >
          pair - the paper's kn = E_pair 2RaRb/(Ra+Rb), ks = nu kn with E_pair the matrix modulus
          for matrix-matrix and the ITZ modulus for aggregate-matrix contacts; yade - YADE's
          per-material harmonic rule (aggregate E = 1/(2/E_itz - 1/E_matrix), physics-spec 8.4).
        type: string
        enum: [pair, yade]
        default: pair
      matrix_E_GPa:
        description: Contact modulus E_c of matrix-matrix contacts (paper CT series 15 GPa).
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 15.0
      itz_E_GPa:
        description: Contact modulus of aggregate-matrix (ITZ) contacts (paper 12 GPa).
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 12.0
      nu:
        description: Ratio ks/kn of every contact (the paper's nu_c; YADE's poisson).
        type: number
        minimum: 0
        maximum: 1
        default: 0.2
      matrix_T_MPa:
        description: Tensile bond strength T of the matrix; bond capacity T min(R)^2 (paper 25 MPa).
        type: number
        minimum: 0
        maximum: 10000
        default: 25.0
      matrix_C_MPa:
        description: Shear cohesion C of the matrix; bond capacity C min(R)^2 (paper 140 MPa).
        type: number
        minimum: 0
        maximum: 10000
        default: 140.0
      itz_T_MPa:
        description: Tensile bond strength of the ITZ (paper 20 MPa).
        type: number
        minimum: 0
        maximum: 10000
        default: 20.0
      itz_C_MPa:
        description: Shear cohesion of the ITZ (paper 112 MPa).
        type: number
        minimum: 0
        maximum: 10000
        default: 112.0
      friction_deg:
        description: Inter-particle friction angle mu of every contact (paper 18 deg).
        type: number
        minimum: 0
        exclusiveMaximum: 90
        default: 18.0
      density_kg_m3:
        description: Density of the spheres (3D spheres, m = rho 4/3 pi r^3; paper 2600).
        type: number
        exclusiveMinimum: 0
        maximum: 100000
        default: 2600.0
      bond_tolerance:
        description: >
          Pairs with centre distance <= bond_tolerance (Ra + Rb) are bonded before step 0 (1 -
          overlapping or touching pairs only); null - 1 + the specimen's bond_tolerance attribute
          (the packing's contact hint, pack.bond_tolerance), or 1 when the file has none.
        type: [number, "null"]
        minimum: 0.5
        maximum: 2.0
        default: null
      bond_capacity:
        description: >
          How a bond's strengths scale with its spheres. radius_squared - tensile T min(R)^2 and
          shear C min(R)^2, the paper's and YADE's (physics-spec 1): a crack across n bonds of
          spheres of radius R carries n T R^2, so the strengths of the solid scale with the
          resolution unless L does too; radius_length - T min(R) L and C min(R) L, L the
          specimen's out-of-plane length: a crack carries T L per unit of its length whatever
          the sphere size, so strength in MPa does not move with d_min at a fixed L;
          radius_mean_squared - T Rm^2 and C Rm^2, Rm the two spheres' mean radius (a
          diagnosis of the paper's strengths, BENCHMARKS.md paper). Neither of the last two is
          the paper's law: a run with one says so on the report's first page.
        enum: [radius_squared, radius_length, radius_mean_squared]
        default: radius_squared
      loading_stiffness_factor:
        description: E of the loading bodies / matrix E; null takes the specimen file's /loading attribute.
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 1.0e+6
        default: null
      bearing_zone_mm:
        description: >
          H of the bearing zones (ctdem.dem.bearing), the YADE cross-check's way to a reproducible
          peak: the bonds with both spheres' centres at |y| > D/2 - H (and |x| <
          bearing_zone_half_width_mm) get bearing_zone_factor times their tensile and shear
          strength; must be below D/2; null - off. A run with zones warns and writes sim.h5's
          bearing_zone_* attributes: its peak is not the plain material's.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
      bearing_zone_factor:
        description: F, the strength factor of the bonds in the bearing zones (cross-check 10).
        type: number
        minimum: 1
        maximum: 1.0e+6
        default: 10.0
      bearing_zone_half_width_mm:
        description: W, the zones' half width (|x| < W); null - the whole width of the disc.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null

  dem:
    description: Stage 4, numerics and loading of the Brazilian test (ctdem.dem).
    type: object
    additionalProperties: false
    default: {}
    properties:
      control:
        description: >
          cmod - a servo moves the top body so that CMOD grows at cmod_rate_m_s (it may move the
          top back up, following snap-back); velocity - the top body moves down at velocity_m_s.
        type: string
        enum: [cmod, velocity]
        default: cmod
      velocity_m_s:
        description: Downward speed of the top loading body under velocity control.
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.02
      cmod_rate_m_s:
        description: Rate of CMOD growth under CMOD control, m/s (quasi-static on the sample discs, BENCHMARKS.md loading rate).
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.002
      cmod_gain_per_s:
        description: Gain of the CMOD servo, top speed = gain x (target CMOD - CMOD).
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+9
        default: 20000.0
      servo_max_velocity_m_s:
        description: Largest top speed (either way) the CMOD servo may command (keeps it quasi-static while a loader seeks contact).
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.01
      damping:
        description: Local non-viscous damping alpha_d (paper 0.08).
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.08
      dt_s:
        description: Fixed time step (paper 1e-8 s); null - dt_safety x the critical step.
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 1
        default: null
      mass_scaling:
        description: >
          Density scaling factor f >= 1 applied to every mass and inertia (particles and
          clusters): the critical step grows by sqrt(f), inertial effects by f. Logged and
          stored as the sim.h5 attribute mass_scaling. 1 = physical masses.
        type: number
        minimum: 1
        maximum: 1000000
        default: 1.0
      dt_safety:
        description: Time step as a fraction of the global-stiffness critical step.
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.8
      dt_include_kr:
        description: >
          Add YADE's kr = 2 ra rb ks rotational term to the critical-step estimate, as YADE's
          GlobalStiffnessTimeStepper does although no contact moment acts (1.6x smaller dt in the
          bulk, ~20x for a sphere on a 125 mm rod). false - the stiffness of the forces integrated.
        type: boolean
        default: false
      skin_factor:
        description: Neighbour-list skin as a fraction of the mean specimen radius.
        type: number
        exclusiveMinimum: 0
        maximum: 5
        default: 0.2
      yade_compat:
        description: >
          Reproduce YADE exactly - a broken contact is removed at un < u0 and re-contacts fresh
          from u0 = 0; damping energy is booked on driven bodies too, and shear-break energy as
          YADE's shearDissip plus an untracked rest. false - the broken contact keeps u0
          (Fn = kn max(0, un - u0)) until the spheres separate.
        type: boolean
        default: false
      cluster_damping:
        description: second_order - damping as for spheres (YADE >= 2018-04); first_order - pre-2018 torque damping.
        type: string
        enum: [second_order, first_order]
        default: second_order
      stop_fraction:
        description: Stop when P falls below this fraction of P_max after the peak.
        type: number
        minimum: 0
        maximum: 1
        default: 0.3
      stop_cmod_over_d:
        description: >
          Stop past the peak once CMOD has grown by this fraction of D since the peak, the
          crack open through (3 times the CMOD/D of the sample's early peaks, 0.3 per mille; the
          softening to 0.6 P_max lies within it on the sample's discs): the halves of a disc split
          under wide strips bear on them again and would be squeezed on and on; a stop
          criterion, the run is complete (null - off). Until P has also fallen below 0.8
          P_max after the peak (the state the FPZ width is read at) the test goes on, up to 3
          times this growth (ctdem.analysis.completeness.STOP_CMOD_CAP), unless P climbs back
          to 0.95 P_max (the halves bear on the loaders again).
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 1
        default: 0.001
      max_cmod_mm:
        description: Stop when CMOD reaches this (null - no limit).
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 1000
        default: null
      max_displacement_mm:
        description: Stop when the top body has moved down this much (null - no limit).
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 1000
        default: null
      max_steps:
        description: Stop after this many steps whatever happens.
        type: integer
        minimum: 1
        maximum: 100000000000
        default: 20000000
      output_every_steps:
        description: Steps between two rows of the time series.
        type: integer
        minimum: 1
        maximum: 100000000
        default: 500
      progress_every_steps:
        description: Steps between two progress lines in the log.
        type: integer
        minimum: 1
        maximum: 1000000000
        default: 50000
      checkpoint_every_steps:
        description: Steps between two checkpoints (also written on every stop).
        type: integer
        minimum: 1
        maximum: 100000000000
        default: 1000000
      checkpoint_every_s:
        description: >
          Wall time (s) between two checkpoints, whichever of this and checkpoint_every_steps
          comes first: a killed run resumes from at most this far back.
        type: number
        exclusiveMinimum: 0
        maximum: 86400
        default: 60
      band_width_mm:
        description: Width of the fractured band |x| < w/2 of the band/rest energy split (paper 4 mm).
        type: number
        minimum: 0
        maximum: 10000
        default: 4.0
      residual_limit:
        description: Stop (with a checkpoint) when |W - sum of energies| exceeds this fraction of W (null - no energy check, as in the YADE cross-check's bonding step).
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 10
        default: 0.1
      parallel_min_particles:
        description: Scenes with fewer particles run the serial kernels (they are one block of the step kernels, which threads cannot share); from here up, with more than one thread, the parallel kernels run while they are measured faster than the serial ones (the same bits either way).
        type: integer
        minimum: 0
        maximum: 1000000000
        default: 4096
      preset:
        description: >
          Numerical preset (fast, balanced, accurate; src/ctdem/dem/presets.yaml, chosen by
          benchmarks/trade from the measured speed/accuracy table): its dem keys replace the
          ones given here. null - no preset. `ctdem simulate --preset NAME` sets it.
        type: [string, "null"]
        enum: [null, fast, balanced, accurate]
        default: null
      guard:
        description: Checks before and after a run (ctdem.dem.guard).
        type: object
        additionalProperties: false
        default: {}
        properties:
          max_inertial_number:
            description: >
              Largest inertial number I = (rate / D) d_mean sqrt(rho / T) of a quasi-static
              test; above it a warning is logged and sim.h5 says quasi_static = false.
            type: number
            exclusiveMinimum: 0
            default: 1.0e-4
          rate_guard:
            description: >
              Raise a loading rate so slow that the estimated test would exceed dem.max_steps
              (never beyond max_inertial_number; then the run is refused). Off by default:
              a changed rate changes the physics, so it is never silent (logged, and stored
              as rate_guard_factor in sim.h5); off, a run that would exceed max_steps is
              only warned about.
            type: boolean
            default: false
          min_particles_across:
            description: Smallest disc accepted, in mean particle diameters across D.
            type: number
            minimum: 0
            default: 5
          memory_limit_gb:
            description: >
              Refuse a run whose predicted memory is above this (GiB); null - the memory
              available when the run starts.
            type: [number, "null"]
            exclusiveMinimum: 0
            default: null
          convergence_check:
            description: >
              Rerun the specimen at half the loading rate and write the change in sigma_max
              to <sim>.convergence.json (doubles the cost; `ctdem simulate --convergence-check`).
            type: boolean
            default: false

  analysis:
    description: Stage 5, metrics from a simulation (ctdem.analysis).
    type: object
    additionalProperties: false
    default: {}
    properties:
      thickness_mm:
        description: >
          Out-of-plane length L in sigma = 2 P / (pi D L), mm; null takes the specimen's
          thickness_m from sim.h5.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
      alpha_upper:
        description: >
          Upper end of the fit window of the brittleness angle alpha (initial softening branch
          of sigma against CMOD/D), as a fraction of sigma_max.
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.9
      alpha_lower:
        description: Lower end of the alpha fit window, as a fraction of sigma_max (< alpha_upper).
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.6
      alpha_cmod_unit:
        description: >
          Unit of CMOD/D on the abscissa of the alpha fit (sigma in MPa); alpha depends on it,
          so compare alphas only with the same unit.
        type: string
        enum: [permille, percent]
        default: permille
      snap_back_tolerance:
        description: >
          Smallest fall-back of the top displacement v after the peak, while CMOD grows, that
          flags a snap-back, as a fraction of the largest v.
        type: number
        minimum: 0
        maximum: 1
        default: 0.005
      fpz_state:
        description: Snapshot the FPZ width is measured at (the paper used 0.8 P_max after the peak).
        type: string
        enum: [pre80, peak, post80, end]
        default: post80
      fpz_strip_mm:
        description: Height of the mid-height strip for the FPZ width and the crack displacements, mm.
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 10.0
      fpz_bin_mm:
        description: >
          Step of the FPZ search after its coarse pass (then refined to a tenth) and the
          smallest width it reports, mm.
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.5
      fpz_threshold:
        description: >
          The FPZ is the ramp of a least-squares fit
          ux = a + b x + c y + (J + K y) ramp((x - xc) / w) over the mid-height strip, loose
          particles left out (vertical, or along the median line of the bonds broken in the
          strip, x - s y for x, where that explains more); the jump counts only if it
          explains at least this share of the variance the uniform part leaves (else the
          width is NaN: no localized zone).
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.5
      fpz_quantile:
        description: >
          Cross-check: the broken-bond band width is the q to 1-q spread of the x of the broken
          bonds' midpoints in the mid-height strip, divided by 1 - 2q.
        type: number
        minimum: 0
        exclusiveMaximum: 0.5
        default: 0.05
      strong_force_fraction:
        description: >
          A normal force is strong above this fraction of the largest of its sign; also the
          default force-chain threshold of `ctdem export` (--force-chain-fraction).
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.5
      curve_points:
        description: Samples of the sigma-v/D and P-CMOD curves kept in metrics.json.
        type: integer
        minimum: 10
        maximum: 100000
        default: 400

  report:
    description: Stage 6, the size-effect report (ctdem.report).
    type: object
    additionalProperties: false
    default: {}
    properties:
      size_effect_model:
        description: >
          Size-effect law fitted to sigma_max(D): bazant = B f_t / sqrt(1 + D/D0);
          bazant_residual adds a constant sigma_r (the large-size asymptote); auto takes
          bazant_residual from 4 diameters on, bazant below.
        type: string
        enum: [auto, bazant, bazant_residual]
        default: auto
      fit_failure_modes:
        description: >
          The failure modes (metrics.json failure_mode, ctdem.analysis.failure) whose
          specimens the size-effect fit takes; a specimen of another mode is marked in every
          table and figure and left out. A Brazilian test measures the tensile strength only
          when the disc splits from the centre, hence the default.
        type: array
        minItems: 1
        uniqueItems: true
        items:
          type: string
          enum: [central_split, pole_crushing, mixed, unclassified]
        default: [central_split]
      experiments_csv:
        description: >
          Optional CSV of measured strengths (columns D_mm, sigma_MPa) plotted against the
          simulated size effect; null for none.
        type: [string, "null"]
        default: null
      reference_csv:
        description: >
          Optional CSV of reference numbers to compare the runs with (columns quantity, D_mm,
          D_to_mm, value, source; quantities of ctdem.report.reference.QUANTITIES, e.g. the
          paper's in config/paper/digest.csv): a page of the report and tables/reference.csv
          give each against the mean and 95 % CI of the valid replicates at that D (a drop of
          sigma_max from D_mm to D_to_mm with a bootstrap CI); rows of diameters the report
          lacks are left out; null for none.
        type: [string, "null"]
        default: null
      speed_accuracy_csv:
        description: >
          Optional CSV of the speed/accuracy study of the numerical knobs (benchmarks/), shown
          as a page of the report and copied to tables/speed_accuracy.csv; null for none.
        type: [string, "null"]
        default: null
      magnification:
        description: >
          Displacement magnification of the deformed-specimen figures; null picks one that
          shows the largest displacement as 4 % of D.
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
      dpi:
        description: Resolution of the PNG figures, dots per inch.
        type: integer
        minimum: 50
        maximum: 600
        default: 150

  calibrate:
    description: >
      ctdem calibrate (ctdem.calibrate), not part of the default workflow (target
      `calibrate`): virtual uniaxial tension and compression tests of a rectangle of the
      study's meso-structure, and the micro-parameters (material.matrix_E_GPa, nu,
      matrix_T_MPa, matrix_C_MPa; the ITZ keeps its ratios) that meet the targets, searched
      from the material section's values.
    type: object
    additionalProperties: false
    default: {}
    properties:
      source:
        description: >
          The rectangle tested. assembly - cut from the assembly.h5 of ctdem pack (the
          meso-structure, grading and out-of-plane length L of the study's discs); random -
          packed with pack.random's mesostructure (seed pack.seed); lattice - a regular
          triangular lattice of lattice_diameter_mm spheres (closed-form constants).
        type: string
        enum: [assembly, random, lattice]
        default: assembly
      targets:
        description: The macroscopic values to meet; null - not a target. At least one.
        type: object
        additionalProperties: false
        default: {}
        properties:
          E_GPa:
            description: Young's modulus (the compression test's gauge, 10-50 % of its peak).
            type: [number, "null"]
            exclusiveMinimum: 0
            maximum: 1000
            default: null
          nu:
            description: Poisson's ratio (the same fit; a triangular lattice reaches 0 to 1/3).
            type: [number, "null"]
            exclusiveMinimum: 0
            exclusiveMaximum: 1
            default: null
          f_t_MPa:
            description: Uniaxial tensile strength (peak stress of the tension test).
            type: [number, "null"]
            exclusiveMinimum: 0
            maximum: 10000
            default: null
          f_c_MPa:
            description: Uniaxial compressive strength (peak stress of the compression test).
            type: [number, "null"]
            exclusiveMinimum: 0
            maximum: 10000
            default: null
          f_st_MPa:
            description: >
              Brazilian splitting strength, sigma_max = 2 P_max / (pi D L) of the study's own
              disc of disc_diameter_mm (cut as ctdem cut cuts it, with the specimen section's
              loading, and run under the dem section: ctdem.calibrate.splitting); met by T with
              C at its ratio, like f_t, so not with f_t_MPa. Not with the lattice source.
            type: [number, "null"]
            exclusiveMinimum: 0
            maximum: 10000
            default: null
      parameters:
        description: >
          The material keys to move, each with its target (matrix_E_GPa for E_GPa, nu for nu,
          matrix_T_MPa for f_t_MPa or f_st_MPa, matrix_C_MPa for f_c_MPa); with one strength target and
          both matrix_T_MPa and matrix_C_MPa they scale together. null - the targets' own,
          T and C together for a single strength target.
        type: [array, "null"]
        uniqueItems: true
        minItems: 1
        items:
          type: string
          enum: [matrix_E_GPa, nu, matrix_T_MPa, matrix_C_MPa]
        default: null
      width_mm:
        description: Width of the test rectangle (at least 8 mean sphere diameters).
        type: number
        exclusiveMinimum: 0
        maximum: 10000
        default: 12.0
      height_mm:
        description: >
          Height of the test rectangle, between the platens (at least 4 widths: the grips,
          one width deep at each end, must not pass the gauge at a quarter of the height).
        type: number
        exclusiveMinimum: 0
        maximum: 10000
        default: 48.0
      center_mm:
        description: Centre [x_mm, y_mm] of the rectangle in the assembly; null - the field's centre.
        type: [array, "null"]
        items: {type: number, minimum: -10000, maximum: 10000}
        minItems: 2
        maxItems: 2
        default: null
      disc_diameter_mm:
        description: >
          Diameter of the splitting test's disc (targets.f_st_MPa); null - the smallest of
          specimen.diameters_mm.
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 10000
        default: null
      lattice_diameter_mm:
        description: Sphere diameter of the lattice source (its L as well).
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 1.0
      tolerance:
        description: Largest relative misfit |measured / target - 1| accepted for every target.
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.01
      max_iterations:
        description: Most virtual-test sets (parameter sets tried, one log line each) before giving up.
        type: integer
        minimum: 1
        maximum: 1000
        default: 12
      steps_to_peak:
        description: >
          Time steps to each test's strain scale (T/E_c in tension, 2 C/E_c in compression);
          more is slower and closer to quasi-static (on a 12 x 48 mm cut of the sample's
          assembly E is 7.0 GPa at 60,000 and 120,000 steps, 6.5 at 10,000).
        type: integer
        minimum: 100
        maximum: 10000000
        default: 60000

  calibration:
    description: >
      The record a calibration.yaml carries beside its material section (ctdem
      calibrate; docs/file-formats.md), taken as it is so that the file can be given as
      --configfile / --config; read by no stage.
    type: [object, "null"]
    default: null
