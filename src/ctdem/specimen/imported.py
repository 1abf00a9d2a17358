"""A specimen from a packing made elsewhere (YADE, LIGGGHTS, by hand): ``ctdem import``."""

from __future__ import annotations

import logging

import numpy as np

from ctdem.errors import InputError
from ctdem.formats.assembly import Assembly
from ctdem.formats.packing_csv import CSV_PHASES, read_packing_csv
from ctdem.formats.specimen import Specimen
from ctdem.specimen.build import make_specimen, stiffness_factor
from ctdem.specimen.checks import (
    CONNECT_FACTOR,
    check_connected,
    check_distinct_centres,
    check_memory,
    check_plausible,
)
from ctdem.specimen.cut import subset_assembly
from ctdem.specimen.gauge import cmod_gauge

__all__ = ["import_csv"]


log = logging.getLogger(__name__)


def import_csv(path, config, loading=None, *, allow_implausible=False) -> Specimen:
    """A specimen from a packing CSV; rows ``load_top``/``load_bottom`` are the loaders.

    The disc is centred on (0, 0) by the middle of its bounding box when it is off by more
    than 1e-3 D; D is twice the largest ``|centre| + r``.  Without loading rows the
    loading bodies are generated (``loading``, default ``specimen.loading``).  The stored
    ``bond_tolerance`` hint is 0: bonds where spheres touch or overlap, as YADE makes them
    by default (the solver's ``material.bond_tolerance`` overrides it).

    Before anything is built the packing is checked (:mod:`ctdem.specimen.checks`): memory
    and coincident centres always, a plausible size and one connected body unless
    ``allow_implausible``.
    """
    x, y, r, names, cluster = read_packing_csv(path)
    pack_cfg, spec_cfg = config["pack"], config["specimen"]
    is_top = names == "load_top"
    is_bottom = names == "load_bottom"
    body = ~(is_top | is_bottom)
    if not body.any():
        raise InputError(path, "phase", "only loading rows", "add the specimen's spheres")
    if is_top.any() != is_bottom.any():
        raise InputError(path, "phase", "load_top and load_bottom must come together",
                         "mark both loading bodies, or neither")
    check_distinct_centres(x, y, r, path)
    extent = float(max(np.ptp(x), np.ptp(y)) + 2 * np.max(r))
    check_memory(x.size, extent, float(np.quantile(2 * r, 0.75)) * CONNECT_FACTOR, path,
                 "x_m, y_m, r_m")
    x0 = (np.min(x[body] - r[body]) + np.max(x[body] + r[body])) / 2
    y0 = (np.min(y[body] - r[body]) + np.max(y[body] + r[body])) / 2
    diameter = 2 * np.max(np.hypot(x[body] - x0, y[body] - y0) + r[body])
    if np.hypot(x0, y0) > 1e-3 * diameter:
        x, y = x - x0, y - y0
        log.info("%s: moved the disc centre from (%.4g, %.4g) m to (0, 0)", path, x0, y0)
    diameter = float(2 * np.max(np.hypot(x[body], y[body]) + r[body]))
    check_connected(x[body], y[body], r[body], path, rows=np.flatnonzero(body),
                    allow=allow_implausible)
    check_plausible(diameter, r[body], path, allow=allow_implausible)
    phase = np.array([CSV_PHASES[n] for n in names], np.uint8)
    density = float(pack_cfg["density_kg_m3"])
    thickness = spec_cfg.get("thickness_mm") or pack_cfg.get("thickness_mm")
    thickness = 1e-3 * thickness if thickness else float(2 * r[body].mean())
    # body spheres first, loading rows after, as a cut specimen
    order = np.concatenate([np.flatnonzero(body), np.flatnonzero(is_top),
                            np.flatnonzero(is_bottom)])
    cl = cluster[order]
    asm = Assembly(x[order], y[order], r[order], phase[order], cl.astype(np.int32),
                   np.empty(0), np.empty(0), np.empty(0), np.empty(0), density, thickness,
                   pack_cfg["mass_rule"], {"mesostructure": "import", "bond_tolerance": 0.0})
    n_body = int(body.sum())
    if is_top.any():
        asm = subset_assembly(asm, np.arange(asm.n))
        top = np.arange(n_body, n_body + int(is_top.sum()))
        bottom = np.arange(top[-1] + 1, asm.n)
        kind = "rod" if top.size == 1 and bottom.size == 1 else "plates"
        gauge = spec_cfg.get("cmod_gauge_mm")
        left, right, length = cmod_gauge(asm, diameter, spec_cfg["cmod_kind"],
                                         1e-3 * gauge if gauge else None,
                                         tuple(1e-3 * np.asarray(spec_cfg["cmod_area_mm"])),
                                         spec_cfg["cmod_max_fraction"])
        return Specimen(asm, diameter, top, bottom, kind,
                        stiffness_factor(dict(spec_cfg, loading=kind)), left,
                        right, spec_cfg["cmod_kind"], length)
    asm = subset_assembly(asm, np.arange(asm.n))
    cfg = dict(spec_cfg, loading=loading or spec_cfg["loading"])
    return make_specimen(asm, diameter, cfg)
