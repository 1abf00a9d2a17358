"""The size of a packing before it is made: expected sphere counts and the memory they need.

A phase map whose pixel size is wrong by a factor of 1000, or a random disc given in metres
where millimetres were meant, asks for 1e11 spheres; :func:`check_phase_map` and
:func:`check_random` refuse such a packing in one line before the grading draws its radii.
The per-sphere cost is an upper bound of what the packing holds at its peak (radii drawn
with a margin, positions, the advancing front, the cell grid, the contact list of the
report): a random D = 150 mm disc of 44,725 spheres (config/paper.yaml) peaked 70 MiB above
the interpreter with ctdem.pack imported, 1.6 KiB a sphere with every fixed cost included
(maximum resident set, /usr/bin/time), so 2 KiB bounds it.
"""

from __future__ import annotations

import numpy as np

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX
from ctdem.memory import check_fits
from ctdem.pack.grading import Grading, parse_grading

__all__ = ["BYTES_PER_SPHERE", "BYTES_PER_CELL", "expected_spheres", "check_phase_map",
           "check_random"]

#: peak bytes per sphere of a packing (an upper bound; module docstring)
BYTES_PER_SPHERE = 2048
#: bytes per cell of the float64 grids a packing builds (signed distance, front, cells)
BYTES_PER_CELL = 64
#: the margin of radii the grading draws over the area it fills (Grading.draw)
DRAW_MARGIN = 1.3


def expected_spheres(grading: Grading, area_m2: float) -> float:
    """Spheres the grading draws to fill ``area_m2`` (its margin included)."""
    return DRAW_MARGIN * grading.number_per_area(1.0) * area_m2 + 8 * len(grading)


def _need(spheres: float, cells: float) -> float:
    return spheres * BYTES_PER_SPHERE + cells * BYTES_PER_CELL


def check_phase_map(phase, pixel_size_m: float, pack_cfg: dict, source) -> None:
    """Refuse packing a phase map whose spheres would not fit in memory.

    Parameters
    ----------
    phase : (M, N) ndarray of uint8
        Phase codes.
    pixel_size_m : float
        Pixel size, m.
    pack_cfg : dict
        The validated ``pack`` section.
    source : path-like
        The phase map, for the message.

    Raises
    ------
    InputError
        Naming ``pixel_size_m``, the sphere count and the memory.
    """
    grading = parse_grading(pack_cfg["matrix_grading"], source, "pack.matrix_grading")
    pixel_area = pixel_size_m**2
    matrix_area = float(np.count_nonzero(phase == PHASE_MATRIX)) * pixel_area
    grain_area = float(np.count_nonzero(phase == PHASE_AGGREGATE)) * pixel_area
    cluster_d = 1e-3 * pack_cfg["cluster_sphere_diameter_mm"]
    spheres = expected_spheres(grading, matrix_area) + 1.2 * grain_area / cluster_d**2
    field = phase.size * pixel_area
    cells = phase.size + field / float(np.min(grading.d_min)) ** 2
    rows, cols = phase.shape
    check_fits(_need(spheres, cells), source=source, field="pixel_size_m",
               what=f"a {cols * pixel_size_m:.4g} x {rows * pixel_size_m:.4g} m field of "
                    f"{spheres:.3g} spheres",
               fix="check the pixel size (m) of the phase map")


def check_random(diameter_m: float, pack_cfg: dict, source) -> None:
    """Refuse a random mesostructure of ``diameter_m`` whose spheres would not fit."""
    rcfg = pack_cfg["random"]
    grading = parse_grading(rcfg["grading"], source, "pack.random.grading")
    height = 1e-3 * rcfg["height_mm"] if rcfg["shape"] == "rectangle" else None
    area = diameter_m * height if height else np.pi * diameter_m**2 / 4
    spacing = min(0.5e-3, diameter_m / 200)  # the grid of ctdem.pack.random.random_domain
    cells = area / spacing**2 + area / float(np.min(grading.d_min)) ** 2
    spheres = expected_spheres(grading, area)
    check_fits(_need(spheres, cells), source=source, field="--diameter-mm",
               what=f"a D = {diameter_m * 1e3:.4g} mm disc of {spheres:.3g} spheres",
               fix="give the diameter in mm")
