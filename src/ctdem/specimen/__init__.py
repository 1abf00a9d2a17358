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
``rod``, one large stiff sphere at the top and at the bottom (paper Sect. 4); ``plates``,
a row of touching stiff spheres of width b = D/6 (Sect. 8).  The CMOD gauge is two groups of
particles: ``areas`` (two 5 x 15 mm areas 40 mm apart at mid-height) or ``spheres`` (two
spheres 65 mm apart), scaled down where D is too small.

``import``: the same specimen file from a CSV of ``x_m, y_m, r_m[, phase, cluster]``.
"""

from __future__ import annotations

import logging

import numpy as np

from ctdem.codes import PHASE_LOAD
from ctdem.errors import InputError
from ctdem.formats.assembly import read_assembly
from ctdem.formats.specimen import write_specimen
from ctdem.specimen.build import make_specimen
from ctdem.specimen.cut import clean_disc, cut_disc
from ctdem.specimen.imported import import_csv
from ctdem.specimen.loading import rod_contacts, seat_rods

__all__ = ["run_cut", "run_import"]


log = logging.getLogger(__name__)


def run_cut(assembly_path, out_path, diameter, config, center=None, figure_path=None):
    """``ctdem cut``: read an assembly, cut a disc, add loading and gauge, write it."""
    if not np.isfinite(diameter) or diameter <= 0:
        raise InputError(None, "--diameter-mm", f"must be positive, got {diameter * 1e3:g}",
                         "give the disc diameter in mm")
    spec_cfg = config["specimen"]
    asm = read_assembly(assembly_path)
    if center is None and spec_cfg.get("center_mm") is not None:
        center = tuple(1e-3 * np.asarray(spec_cfg["center_mm"], float))
    disc = cut_disc(asm, diameter, center, source=str(assembly_path))
    if spec_cfg.get("thickness_mm"):
        disc.thickness = 1e-3 * spec_cfg["thickness_mm"]
    min_members = int(spec_cfg.get("min_cluster_members", 5))
    min_bonds = int(spec_cfg.get("min_bonds", 2))
    n_cut = disc.n
    disc, clean = clean_disc(disc, min_members, min_bonds)
    if disc.n == 0:
        raise InputError(assembly_path, "specimen.min_bonds",
                         "no sphere of the disc has enough bonds to stay",
                         "give a larger diameter or a smaller specimen.min_bonds")
    seat = {}
    if spec_cfg["loading"] == "rod":
        rod = spec_cfg.get("rod_radius_mm")
        disc, seat = seat_rods(disc, 1e-3 * rod if rod else 5.0 * diameter,
                               int(spec_cfg.get("rod_seat_spheres", 3)),
                               1e-3 * float(spec_cfg.get("rod_seat_gap_mm", 0.02)),
                               1e-3 * float(spec_cfg.get("rod_seat_max_depth_mm", 1.0)),
                               0.5 * spec_cfg.get("plate_width_fraction", 1 / 6) * diameter,
                               min_members, min_bonds)
    spec = make_specimen(disc, diameter, spec_cfg)
    spec.cut_report = dict(clean, spheres_cut=n_cut, spheres_kept=disc.n,
                           seat=seat, contacts_top=rod_contacts(spec.asm, spec.top),
                           contacts_bottom=rod_contacts(spec.asm, spec.bottom))
    log.info("cut D = %.0f mm: %d spheres, %d clusters, %s loading, CMOD gauge %.1f mm",
             diameter * 1e3, int((spec.asm.phase != PHASE_LOAD).sum()),
             spec.asm.cluster_mass.size, spec.loading_kind, spec.gauge_length * 1e3)
    log.info("cut D = %.0f mm: of %d spheres in the disc dropped %d in %d cluster fragments "
             "(< %d members), %d loosely held (< %d bonds) or off the main body; "
             "pole seats %s; loaders touch %d (top) and %d (bottom) spheres",
             diameter * 1e3, n_cut, clean["fragment_spheres_dropped"],
             clean["fragments_dropped"], min_members, clean["loose_spheres_dropped"],
             min_bonds, seat, spec.cut_report["contacts_top"],
             spec.cut_report["contacts_bottom"])
    write_specimen(out_path, spec, inputs=[assembly_path],
                   parameters={"specimen": spec_cfg, "diameter_m": diameter,
                               "center_m": center})
    if figure_path is not None:
        from ctdem.specimen.figures import specimen_figure
        specimen_figure(spec, figure_path)
    return spec


def run_import(csv_path, out_path, config, loading=None, figure_path=None):
    """``ctdem import``: a specimen file from a packing CSV."""
    spec = import_csv(csv_path, config, loading)
    log.info("imported %d spheres (%d clusters), D = %.1f mm, %s loading",
             int((spec.asm.phase != PHASE_LOAD).sum()), spec.asm.cluster_mass.size,
             spec.diameter * 1e3, spec.loading_kind)
    write_specimen(out_path, spec, inputs=[csv_path],
                   parameters={"specimen": config["specimen"], "pack": config["pack"],
                               "loading": loading})
    if figure_path is not None:
        from ctdem.specimen.figures import specimen_figure
        specimen_figure(spec, figure_path)
    return spec
