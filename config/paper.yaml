# The reference paper's study (Suchorzewski et al. 2018, shared/paper/DIGEST.md), both series:
#   snakemake --configfile config/paper.yaml -j2          (results/paper/<sample>/report.pdf)
# The samples sheet config/paper/samples.tsv holds the series, one row each; each row's own
# file in config/paper/ holds what differs for it (diameters, grading, material):
# - ct: the CT series (Sect. 4), D = 150 and 50 mm cut from one slice; the bundled sample is
#   50 x 60 mm, so the demonstration slice is the sample mirrored 4 x 3 times
#   (data/paper/mirror_tile.py, 200 x 180 mm; give your own 150 mm slice in the sheet instead);
# - ct-dmin0.10: the same slice with the paper's 0.10 mm matrix spheres, D = 50 mm;
# - random: the size series (Sect. 8), random mesostructures of D = 74, 100, 150 and 290 mm
#   with plates b = D/6, the Sect. 8 material and grading, three pack seeds per diameter.
# This file holds what the series share: the CT series' values, which the other rows override.
samples: config/paper/samples.tsv
results_dir: results/paper

segment:
  roi: auto
  bias_correction: none           # the demonstration slice is corrected before it is tiled
  threshold_method: otsu_midpoint
  min_aggregate_diameter_mm: 2.0
  min_void_diameter_mm: 1.0

# --- pack (stage 2) -------------------------------------------------------------------------
# CT series (Sect. 4): aggregates 2-12 mm as rigid clusters of 1 mm spheres, cement matrix
# 0.35-2 mm. Random series (Sect. 8): spheres >= 2 mm are aggregates. The paper's literal
# grading (0.1-0.125 mm 20 %, 0.125-2 mm 30 %, 2-12 mm 50 %, shares of the solid area) would
# need about 15 spheres per mm^2 (1M spheres at D = 290 mm), while the paper reports 10k-173k
# (2.3-2.6 per mm^2). Keeping its classes and 50 % aggregates, a 0.2 % fine class gives those
# counts (10,851 and 20,227 spheres at D = 74 and 100 mm), so that is used here.
pack:
  seed: 0
  matrix_grading:
    - {d_min_mm: 0.35, d_max_mm: 0.5, percent: 9.1}
    - {d_min_mm: 0.5, d_max_mm: 1.0, percent: 30.3}
    - {d_min_mm: 1.0, d_max_mm: 2.0, percent: 60.6}
  cluster_sphere_diameter_mm: 1.0
  mass_rule: union
  density_kg_m3: 2600
  random:
    shape: disc
    aggregate_min_diameter_mm: 2.0
    grading:
      - {d_min_mm: 0.1, d_max_mm: 0.125, percent: 0.2}
      - {d_min_mm: 0.125, d_max_mm: 2.0, percent: 49.8}
      - {d_min_mm: 2.0, d_max_mm: 12.0, percent: 50.0}

# --- specimen (stage 3) ---------------------------------------------------------------------
# CT series: D = 150 mm and 50 mm, three loading axes each (0, 60, 120 deg) about the slice's
# centre; CMOD between two 5 x 15 mm areas 40 mm apart (Sect. 4). The paper loaded this series
# through one stiff sphere at each pole (loading: rod); ctdem's default bearing strips
# (b = D/4) are kept, since under the rod the sample's discs fail at the poles (BENCHMARKS.md,
# failure mode) and a Brazilian test measures the splitting strength only when the disc splits
# in the centre.
specimen:
  diameters_mm: [50, 150]
  replicates: 3
  replicate_seeds: null           # the axes 0, 60, 120 deg of one matrix (as measured so far)
  spares: 2                       # a disc that does not split from its centre is replaced
  loading: strips
  cmod_kind: areas
  cmod_gauge_mm: 40
  cmod_area_mm: [5, 15]

analysis:
  fpz_state: post80
  fpz_strip_mm: 10.0

report:
  reference_csv: config/paper/digest.csv   # the paper's numbers against each series' runs

# --- material and dem (stage 4) ---------------------------------------------------------------
# CT series (Sect. 4): matrix E_c 15 GPa, C 140 MPa, T 25 MPa; ITZ 12 / 112 / 20; nu_c 0.2,
# mu 18 deg, alpha_d 0.08, rho 2600. (Random series, Sect. 8: config/paper/random.yaml.)
material:
  stiffness_rule: pair
  matrix_E_GPa: 15.0
  itz_E_GPa: 12.0
  nu: 0.2
  matrix_T_MPa: 25.0
  matrix_C_MPa: 140.0
  itz_T_MPa: 20.0
  itz_C_MPa: 112.0
  friction_deg: 18.0
  density_kg_m3: 2600.0
# The paper drove the top so that CMOD grew linearly, at dt 1e-8 s. Here the top moves at
# 0.05 m/s with the automatic step (0.8 x critical): in the trade study (BENCHMARKS.md, trade)
# that rate and step are within the noise floor of the reference (4 x slower, 0.5 x critical)
# on both kinds of disc, and CMOD control at 2 mm/s costs 20 x more on the random D = 74 mm
# disc, which would put D = 290 mm at days on two cores. The post-peak branch, and with it the
# brittleness angle, is then that of a displacement-driven test (no snap-back followed).
dem:
  control: velocity
  velocity_m_s: 0.05
  damping: 0.08
  dt_s: null
  dt_safety: 0.8
  stop_fraction: 0.5
