"""Bearing zones: stronger bonds near the loaded poles, a named and reported option.

The YADE cross-check made its peak reproducible by giving the bonds near the loaders F
times their strength (benchmarks/yade_crosscheck, result.md section 4): a bond is in a
bearing zone when both its spheres have their centre at ``|y| > R - H`` (R = D/2, H =
``material.bearing_zone_mm``) and, with ``material.bearing_zone_half_width_mm`` = W, at
``|x| < W``; loading bodies are never in a zone.  Such a bond's tensile strength and shear
cohesion are multiplied by F = ``material.bearing_zone_factor``, in the bond table and on
the interaction list, before the first step.  The peak is then no longer the plain
material's: a run with bearing zones says so in a warning and in sim.h5's attributes.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from ctdem.codes import KIND_TOP
from ctdem.errors import InputError

__all__ = ["zone_bonds", "strengthen", "sim_attrs"]

log = logging.getLogger(__name__)


def _zone(scene, material):
    """(height_m, y_min_m, half_width_m, factor) of the configured zones, or None when off.

    ``y_min_m = 1e-3 (R_mm - H_mm)``, computed in mm as the cross-check's hook did, so that
    the option picks the same bonds to the bit.
    """
    height_mm = material.get("bearing_zone_mm")
    if height_mm is None:
        return None
    radius_mm = 0.5e3 * scene.diameter_m
    if not height_mm < radius_mm:
        raise InputError(scene.source, "material.bearing_zone_mm",
                         f"{height_mm:g} mm is not below the disc's radius {radius_mm:g} mm",
                         "use a height below D/2 (or null: no bearing zones)")
    half_width_mm = material.get("bearing_zone_half_width_mm")
    half_width_m = math.inf if half_width_mm is None else 1e-3 * half_width_mm
    y_min_m = 1e-3 * (radius_mm - height_mm)
    return 1e-3 * height_mm, y_min_m, half_width_m, float(material["bearing_zone_factor"])


def zone_bonds(scene, bonds, y_min_m, half_width_m=math.inf):
    """Mask of the bonds whose two spheres both lie in a bearing zone.

    Parameters
    ----------
    scene : Scene
    bonds : dict of ndarray
        The bond table (``i, j``).
    y_min_m : float
        A sphere is in a zone when its initial centre has ``|y| > y_min_m`` (D/2 - H).
    half_width_m : float
        W: and ``|x| < W`` (inf: the whole width).

    Returns
    -------
    (n_bonds,) bool ndarray
    """
    zone = np.abs(scene.y) > y_min_m
    if math.isfinite(half_width_m):
        zone &= np.abs(scene.x) < half_width_m
    zone &= scene.kind < KIND_TOP  # spheres of the disc, not the loaders
    return zone[bonds["i"]] & zone[bonds["j"]]


def strengthen(state, material) -> int:
    """Give the bonds of the bearing zones F times their strength; return how many.

    Parameters
    ----------
    state : SimState
        Before its first step (the bond table and interaction list are changed in place).
    material : dict
        The validated ``material`` section (``bearing_zone_mm`` null: nothing happens).

    Returns
    -------
    int
        Bonds strengthened (0 when the option is off).

    Raises
    ------
    InputError
        ``bearing_zone_mm`` is not below the disc's radius.
    """
    zone = _zone(state.scene, material)
    if zone is None:
        return 0
    height_m, y_min_m, half_width_m, factor = zone
    strong = zone_bonds(state.scene, state.bonds, y_min_m, half_width_m)
    state.bonds["tensile_strength"][strong] *= factor
    state.bonds["shear_cohesion"][strong] *= factor
    it = state.inter
    has = it["bond"] >= 0
    it["an"][has] = state.bonds["tensile_strength"][it["bond"][has]]
    it["as_"][has] = state.bonds["shear_cohesion"][it["bond"][has]]
    count = int(np.count_nonzero(strong))
    log.warning("bearing zones: %d bonds within %g mm of the poles have %g x their strength: "
                "the peak is not the plain material's", count, 1e3 * height_m, factor)
    return count


def sim_attrs(scene, material, count) -> dict:
    """sim.h5's root attributes of the option: H in m (0 off), F (1 off), W, bonds."""
    zone = _zone(scene, material)
    if zone is None:
        return {"bearing_zone_m": 0.0, "bearing_zone_factor": 1.0,
                "bearing_zone_half_width_m": math.inf, "bearing_zone_bonds": 0}
    height_m, _, half_width_m, factor = zone
    return {"bearing_zone_m": height_m, "bearing_zone_factor": factor,
            "bearing_zone_half_width_m": half_width_m, "bearing_zone_bonds": int(count)}
