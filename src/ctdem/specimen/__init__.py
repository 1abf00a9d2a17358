"""Stage 3, cut and import: a disc specimen with its loading bodies and CMOD gauge.

``cut``: a disc of diameter D is cut from an assembly (through the aggregate clusters, as
the paper cut 50 mm from 150 mm): spheres that are not wholly inside are dropped, each
cluster keeps what remains as one rigid body with its mass and inertia recomputed.
The disc is moved to centre (0, 0).  Then :func:`clean_disc` drops what the cut leaves
loose: cluster fragments of fewer than ``min_cluster_members`` members (dropped, not made
free spheres), bodies held by fewer than ``min_bonds`` bonds (hinges), and every part not
connected to the main body; with rod loading :func:`seat_rods` trims each pole so that
the rod sits on a firm sphere and bears on a few spheres after little travel.

Loading bodies (phase 3, never overlapping the disc: each is placed just touching it):
``strips`` (the default), bearing strips as EN 12390-6 and ASTM C496 prescribe, a row of
touching spheres of width b = D/4 as stiff as the matrix, each bedded onto the disc's surface
by at most the strip's thickness (4/150 D), so that the load spreads over b from the start;
``rod``, one large stiff sphere at the top and at the bottom (paper Sect. 4); ``plates``,
a row of touching stiff spheres of width b = D/6 (Sect. 8); ``jaws``, the ISRM suggested
method's curved jaws, a row of touching stiff spheres on an arc whose inner envelope is a
circle of radius 1.5 R touching the pole, over the chord of 10 degrees of the disc.  The
CMOD gauge is two groups of particles: ``areas`` (two 5 x 15 mm areas 40 mm apart at
mid-height) or ``spheres`` (two spheres 65 mm apart), scaled down where D is too small.

``import``: the same specimen file from a CSV of ``x_m, y_m, r_m[, phase, cluster]``
(:mod:`ctdem.formats.packing_csv`, :mod:`ctdem.specimen.imported`).

The stage's entry points, what the CLI verbs and the Snakemake rule call: :func:`run`
(``ctdem cut``) and :func:`run_import` (``ctdem import``).  They are two functions, not one
that dispatches, because their inputs differ in kind and not only in format: a cut takes an
assembly and a diameter and cleans what the cut leaves loose; an import takes a finished
packing that brings its own diameter and possibly its loading bodies, and runs as given.
Both write the specimen file of :mod:`ctdem.formats.specimen`.  The steps live in
:mod:`ctdem.specimen.cut` (cut and clean), :mod:`ctdem.specimen.loading` (loading bodies,
rod seats), :mod:`ctdem.specimen.gauge` (the CMOD gauge), :mod:`ctdem.specimen.build`
(loading and gauge added to a centred disc) and :mod:`ctdem.specimen.figures`.
"""

from __future__ import annotations

import logging
import math

from ctdem.errors import InputError

__all__ = ["run", "run_import"]


log = logging.getLogger(__name__)


def run(assembly, specimen, config, *, diameter_m, center=None, angle_deg=0.0,
        center_index=None, replicate=0, seed=None, figure=None):
    """Stage 3, ``ctdem cut``: read an assembly, cut a disc, add loading and gauge, write it.

    The file records what made it (root attributes ``replicate``, ``angle_deg``, ``seed``,
    ``center_m``; :mod:`ctdem.specimen.replicates`).

    Parameters
    ----------
    assembly : path-like
        ``assembly.h5`` (:func:`ctdem.formats.assembly.read_assembly`).
    specimen : path-like
        ``specimen_{name}.h5`` to write (:mod:`ctdem.formats.specimen`).
    config : dict
        The validated configuration; its ``specimen`` section is used.
    diameter_m : float
        The disc's diameter D (m).
    center : (float, float), optional
        The disc's centre in the assembly (m); default centre ``center_index`` of the
        replicates, else ``specimen.center_mm``, else the field's centre.
    angle_deg : float
        The loading axis, counter-clockwise from the slice's vertical (degrees): the disc is
        cut at the same place and turned so that this diameter is loaded.
    center_index : int, optional
        The replicate centre (:func:`ctdem.specimen.replicates.replicate_center`).
    replicate : int
        The replicate's position among those of its diameter (recorded).
    seed : int, optional
        The pack seed of the assembly (recorded; default ``pack.seed`` of ``config``).
    figure : path-like, optional
        The specimen's figure (PNG).

    Returns
    -------
    Specimen

    Raises
    ------
    InputError
        For a non-positive diameter, a disc that does not fit the field, a replicate centre
        beyond those that fit, or nothing left after the cleaning.
    """
    import numpy as np

    from ctdem.codes import PHASE_LOAD
    from ctdem.formats.assembly import read_assembly, sphere_count
    from ctdem.formats.outputs import claim_outputs
    from ctdem.formats.specimen import write_specimen
    from ctdem.specimen.build import make_specimen
    from ctdem.specimen.checks import check_memory
    from ctdem.specimen.cut import clean_disc, cut_disc, field_of
    from ctdem.specimen.loading import LOADING_BODIES, rod_contacts, seat_rods
    from ctdem.specimen.replicates import replicate_center

    if not np.isfinite(diameter_m) or diameter_m <= 0:
        raise InputError(None, "--diameter-mm", f"must be positive, got {diameter_m * 1e3:g}",
                         "give the disc diameter in mm")
    claim_outputs([assembly], {"-o": specimen, "--figure": figure})
    check_memory(sphere_count(assembly), 0.0, 1.0, assembly, "particles")
    spec_cfg = config["specimen"]
    if not math.isfinite(angle_deg):
        raise InputError(None, "--angle-deg", f"must be finite, got {angle_deg}",
                         "give the loading axis in degrees from the vertical")
    asm = read_assembly(assembly)
    if center is None and center_index is not None:
        center = replicate_center(spec_cfg, int(center_index), field_of(asm), diameter_m,
                                  float(asm.attrs.get("d_max_m", 2 * asm.r.max())))
    if center is None and spec_cfg.get("center_mm") is not None:
        center = tuple(1e-3 * np.asarray(spec_cfg["center_mm"], float))
    disc = cut_disc(asm, diameter_m, center, source=str(assembly),
                    angle=math.radians(angle_deg))
    if spec_cfg.get("thickness_mm"):
        disc.thickness = 1e-3 * spec_cfg["thickness_mm"]
    min_members = int(spec_cfg.get("min_cluster_members", 5))
    min_bonds = int(spec_cfg.get("min_bonds", 2))
    n_cut = disc.n
    disc, clean = clean_disc(disc, min_members, min_bonds)
    if disc.n == 0:
        raise InputError(assembly, "specimen.min_bonds",
                         "no sphere of the disc has enough bonds to stay",
                         "give a larger diameter or a smaller specimen.min_bonds")
    seat = {}
    if LOADING_BODIES[spec_cfg["loading"]].seated:
        rod = spec_cfg.get("rod_radius_mm")
        disc, seat = seat_rods(disc, 1e-3 * rod if rod else 5.0 * diameter_m,
                               int(spec_cfg.get("rod_seat_spheres", 3)),
                               1e-3 * float(spec_cfg.get("rod_seat_gap_mm", 0.02)),
                               1e-3 * float(spec_cfg.get("rod_seat_max_depth_mm", 1.0)),
                               0.5 * spec_cfg.get("plate_width_fraction", 1 / 6) * diameter_m,
                               min_members, min_bonds)
    spec = make_specimen(disc, diameter_m, spec_cfg)
    spec.cut_report = dict(clean, spheres_cut=n_cut, spheres_kept=disc.n,
                           seat=seat, contacts_top=rod_contacts(spec.asm, spec.top),
                           contacts_bottom=rod_contacts(spec.asm, spec.bottom))
    log.info("cut D = %.0f mm: %d spheres, %d clusters, %s loading, CMOD gauge %.1f mm",
             diameter_m * 1e3, int((spec.asm.phase != PHASE_LOAD).sum()),
             spec.asm.cluster_mass.size, spec.loading_kind, spec.gauge_length * 1e3)
    log.info("cut D = %.0f mm: of %d spheres in the disc dropped %d in %d cluster fragments "
             "(< %d members), %d loosely held (< %d bonds) or off the main body; "
             "pole seats %s; loaders touch %d (top) and %d (bottom) spheres",
             diameter_m * 1e3, n_cut, clean["fragment_spheres_dropped"],
             clean["fragments_dropped"], min_members, clean["loose_spheres_dropped"],
             min_bonds, seat, spec.cut_report["contacts_top"],
             spec.cut_report["contacts_bottom"])
    field = field_of(asm)
    center_m = center if center is not None else ((field[0] + field[2]) / 2,
                                                  (field[1] + field[3]) / 2)
    spec.asm.attrs.update(replicate=int(replicate), angle_deg=float(angle_deg),
                          seed=int(config["pack"]["seed"] if seed is None else seed),
                          center_m=[float(center_m[0]), float(center_m[1])])
    write_specimen(specimen, spec, inputs=[assembly],
                   parameters={"specimen": spec_cfg, "diameter_m": diameter_m,
                               "center_m": center, "angle_deg": angle_deg})
    if figure is not None:
        from ctdem.specimen.figures import specimen_figure
        specimen_figure(spec, figure)
    return spec


def run_import(packing, specimen, config, *, loading=None, figure=None,
               allow_implausible=False):
    """Stage 3, ``ctdem import``: a specimen file from a packing CSV.

    Parameters
    ----------
    packing : path-like
        The CSV (:func:`ctdem.formats.packing_csv.read_packing_csv`).
    specimen : path-like
        The specimen file to write.
    config : dict
        The validated configuration: its ``specimen`` and ``pack`` sections.
    loading : str, optional
        A key of :data:`ctdem.specimen.loading.LOADING_BODIES` (rod, plates, jaws, strips): the
        loading bodies to generate when the CSV has none (default
        ``specimen.loading``).
    figure : path-like, optional
        The specimen's figure (PNG).
    allow_implausible : bool
        Import a disc wider than 1 m, a sphere larger than D/4 or spheres off the main body
        as they are (:mod:`ctdem.specimen.checks`), with a warning.

    Returns
    -------
    Specimen
    """
    from ctdem.codes import PHASE_LOAD
    from ctdem.formats.outputs import claim_outputs
    from ctdem.formats.specimen import write_specimen
    from ctdem.specimen.imported import import_csv

    claim_outputs([packing], {"-o": specimen, "--figure": figure})
    spec = import_csv(packing, config, loading, allow_implausible=allow_implausible)
    if allow_implausible:
        log.warning("%s: imported without the plausibility checks (--allow-implausible): "
                    "D = %.4g mm", packing, spec.diameter * 1e3)
    log.info("imported %d spheres (%d clusters), D = %.1f mm, %s loading",
             int((spec.asm.phase != PHASE_LOAD).sum()), spec.asm.cluster_mass.size,
             spec.diameter * 1e3, spec.loading_kind)
    write_specimen(specimen, spec, inputs=[packing],
                   parameters={"specimen": config["specimen"], "pack": config["pack"],
                               "loading": loading})
    if figure is not None:
        from ctdem.specimen.figures import specimen_figure
        specimen_figure(spec, figure)
    return spec
