"""A specimen from a disc centred at (0, 0): its loading bodies and CMOD gauge added."""

from __future__ import annotations

import numpy as np

from ctdem.formats.assembly import Assembly
from ctdem.formats.specimen import Specimen
from ctdem.specimen.gauge import cmod_gauge
from ctdem.specimen.loading import (
    JAW_CONTACT_DEG,
    JAW_RADIUS_FRACTION,
    LOADING_BODIES,
    STRIP_THICKNESS_FRACTION,
    STRIP_WIDTH_FRACTION,
    add_loading,
)

__all__ = ["make_specimen", "stiffness_factor"]


def stiffness_factor(spec_cfg) -> float:
    """E of the loading bodies over the matrix E: ``specimen.stiffness_factor``, or the body's."""
    given = spec_cfg.get("stiffness_factor")
    if given is not None:
        return float(given)
    return LOADING_BODIES[spec_cfg["loading"]].stiffness_factor


def make_specimen(asm: Assembly, diameter, spec_cfg) -> Specimen:
    """Loading bodies and gauge for a disc already centred at (0, 0)."""
    rod = spec_cfg.get("rod_radius_mm")
    jaw_sphere = spec_cfg.get("jaw_sphere_diameter_mm")
    asm, top, bottom = add_loading(
        asm, diameter, spec_cfg["loading"], rod_radius=1e-3 * rod if rod else None,
        plate_width=spec_cfg["plate_width_fraction"] * diameter,
        plate_sphere_radius=0.5e-3 * spec_cfg["plate_sphere_diameter_mm"],
        jaw_radius_fraction=spec_cfg.get("jaw_radius_fraction", JAW_RADIUS_FRACTION),
        jaw_contact_deg=spec_cfg.get("jaw_contact_deg", JAW_CONTACT_DEG),
        jaw_sphere_radius=0.5e-3 * jaw_sphere if jaw_sphere else None,
        strip_width=spec_cfg.get("strip_width_fraction", STRIP_WIDTH_FRACTION) * diameter,
        strip_thickness=spec_cfg.get("strip_thickness_fraction", STRIP_THICKNESS_FRACTION)
        * diameter)
    gauge = spec_cfg.get("cmod_gauge_mm")
    left, right, length = cmod_gauge(asm, diameter, spec_cfg["cmod_kind"],
                                     1e-3 * gauge if gauge else None,
                                     tuple(1e-3 * np.asarray(spec_cfg["cmod_area_mm"])),
                                     spec_cfg["cmod_max_fraction"])
    return Specimen(asm, diameter, top, bottom, spec_cfg["loading"],
                    stiffness_factor(spec_cfg), left, right, spec_cfg["cmod_kind"], length)
