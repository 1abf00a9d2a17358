"""The random 3-phase mesostructure of the paper's Sect. 8: graded spheres in a disc or rectangle.

:func:`random_domain` is the disc (or rectangle) as a :class:`~ctdem.pack.front.Domain`;
:func:`pack_random` fills it (:func:`ctdem.pack.graded.graded_pack`) and calls the spheres
from ``aggregate_min_diameter_mm`` aggregates, the others matrix.
"""

from __future__ import annotations

import numpy as np

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX
from ctdem.errors import InputError
from ctdem.pack.front import Domain
from ctdem.pack.graded import graded_pack
from ctdem.pack.grading import parse_grading
from ctdem.pack.phasemap import make_assembly

__all__ = ["random_domain", "pack_random"]


def random_domain(width, height=None, spacing=None) -> Domain:
    """A disc of diameter ``width`` (``height`` None) or a rectangle, centred at (0, 0)."""
    spacing = spacing or min(0.5e-3, width / 200)
    half_w = width / 2
    half_h = (height if height else width) / 2
    gx = np.arange(-half_w - spacing, half_w + 2 * spacing, spacing)
    gy = np.arange(-half_h - spacing, half_h + 2 * spacing, spacing)
    X, Y = np.meshgrid(gx, gy)
    if height is None:
        dist = half_w - np.hypot(X, Y)
    else:
        dist = np.minimum(half_w - np.abs(X), half_h - np.abs(Y))
    return Domain(np.ascontiguousarray(dist), gx[0], gy[0], spacing,
                  (-half_w, -half_h, half_w, half_h))


def pack_random(diameter, pack_cfg, seed=None, source="config"):
    """A random 3-phase mesostructure (paper Sect. 8) in a disc of ``diameter`` m.

    With ``pack.random.shape: rectangle`` the domain is ``diameter`` wide and
    ``pack.random.height_mm`` high.  Spheres of ``aggregate_min_diameter_mm`` and more are
    aggregates (phase 2, cluster -1); the others matrix; no voids.  ``pack.graded`` applies
    to the random grading, the band centred at x = 0 unless ``center_x_mm`` is set.
    """
    rcfg = pack_cfg["random"]
    grading = parse_grading(rcfg["grading"], source, "pack.random.grading")
    rng = np.random.default_rng(pack_cfg["seed"] if seed is None else seed)
    height = 1e-3 * rcfg["height_mm"] if rcfg["shape"] == "rectangle" else None
    domain = random_domain(diameter, height)
    d_agg = 1e-3 * rcfg["aggregate_min_diameter_mm"]
    graded_cfg = pack_cfg.get("graded", {})
    d_out_mm = graded_cfg.get("outside_d_min_mm", 0.7)
    if graded_cfg.get("band_width_mm") is not None and d_out_mm >= 1e3 * d_agg:
        raise InputError(source, "pack.graded.outside_d_min_mm",
                         f"{d_out_mm:g} mm leaves no matrix outside the band (aggregates "
                         f"from {1e3 * d_agg:g} mm)",
                         "give a diameter below pack.random.aggregate_min_diameter_mm")
    x, y, r, graded = graded_pack(domain, grading, rng, graded_cfg, 0.0, source,
                                  keep_d_min=d_agg)
    agg = 2 * r >= d_agg * (1 - 1e-12)
    ph = np.where(agg, PHASE_AGGREGATE, PHASE_MATRIX).astype(np.uint8)
    cl = np.full(x.size, -1, np.int32)
    table = np.zeros((4, 0))
    half_h = (height or diameter) / 2
    attrs = {"mesostructure": "random", "field_m": [-diameter / 2, -half_h, diameter / 2, half_h],
             "d_max_m": float(2 * r.max()), "random_shape": rcfg["shape"], **graded}
    return make_assembly(x, y, r, ph, cl, table, float(pack_cfg["density_kg_m3"]),
                          dict(pack_cfg, bond_tolerance=rcfg["bond_tolerance"]), attrs)
