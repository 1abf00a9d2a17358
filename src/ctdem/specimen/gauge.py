"""The CMOD gauge: two groups of particles either side of the loaded diameter."""

from __future__ import annotations

import numpy as np

from ctdem.codes import PHASE_LOAD
from ctdem.formats.assembly import Assembly

__all__ = ["cmod_gauge"]


def cmod_gauge(asm: Assembly, diameter, kind="areas", gauge_length=None, area=(5e-3, 15e-3),
               max_fraction=0.8):
    """Particle ids of the two CMOD gauge groups (left, right) and the gauge length used.

    The default gauge length is 40 mm (areas) or 65 mm (spheres), scaled down to
    ``max_fraction * D`` for small discs (the areas shrink by the same factor).
    """
    nominal = gauge_length if gauge_length else (40e-3 if kind == "areas" else 65e-3)
    length = min(nominal, max_fraction * diameter)
    scale = length / nominal
    body = asm.phase != PHASE_LOAD
    ids = np.flatnonzero(body)
    sides = []
    for sign in (-1.0, 1.0):
        gx = sign * length / 2
        if kind == "areas":
            w, h = area[0] * scale, area[1] * scale
            inside = (np.abs(asm.x[ids] - gx) <= w / 2) & (np.abs(asm.y[ids]) <= h / 2)
            if inside.any():
                sides.append(ids[inside])
                continue
        nearest = np.argmin(np.hypot(asm.x[ids] - gx, asm.y[ids]))
        sides.append(ids[[nearest]])
    return sides[0], sides[1], length
