"""Rectangular specimens of the virtual tests: a regular lattice, or a cut from an assembly.

A specimen is a :class:`~ctdem.dem.scene.Scene` whose top and bottom rows of spheres (centres
within :data:`PLATEN_DEPTH_DIAMETERS` mean diameters of the top and bottom edge) are the
platens: ``scene.top`` moves at the prescribed velocity, ``scene.bottom`` stays fixed, both
rigidly (no lateral motion, no rotation: clamped, bonded platens).  Unlike the Brazilian
test's loading bodies they keep the matrix material, so they are bonded to the specimen and
can pull it in tension.  A specimen narrower than :data:`MIN_ACROSS` mean diameters, or
lower than twice that, is refused: the gauge of :mod:`ctdem.calibrate.virtual` needs its
bands a quarter of the height from the clamped platens and side spheres apart from the
bands, and the free edges soften a lattice by about 1/N of its width (measured: E within
1 % at 12 spheres across, tests/calibrate).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ctdem.codes import KIND_TOP, PHASE_LOAD
from ctdem.dem.scene import MAT_MATRIX, build_scene
from ctdem.errors import InputError

__all__ = ["Rectangle", "lattice_rectangle", "cut_rectangle", "MIN_ACROSS",
           "PLATEN_DEPTH_DIAMETERS", "LATTICE_BOND_FACTOR"]

#: fewest mean diameters across the width (twice that along the height)
MIN_ACROSS = 8
#: the lattice's bond tolerance (its spheres touch: 1 + round-off), the solver's default
#: for it unless ``material.bond_tolerance`` is set
LATTICE_BOND_FACTOR = 1.0 + 1e-6
#: spheres whose centre lies within this many mean diameters of the top or bottom edge
#: form the platens
PLATEN_DEPTH_DIAMETERS = 0.5


@dataclasses.dataclass
class Rectangle:
    """A rectangular specimen ready for a virtual test.

    Attributes
    ----------
    scene : Scene
        Platens in ``scene.top`` / ``scene.bottom`` (matrix material, bonded).
    width_m : float
        Width the stress is computed with (``sigma = P / (width_m L)``).
    height_m : float
        Distance between the platens' sphere centres at the start.
    spacing_m : float or None
        Lattice spacing d (None for an assembly cut).
    source : str
        What it was made from.
    """

    scene: object
    width_m: float
    height_m: float
    spacing_m: float | None
    source: str


def _check_size(width_m, height_m, d_mean_m, source):
    across = width_m / d_mean_m
    along = height_m / d_mean_m
    if across < MIN_ACROSS or along < 2 * MIN_ACROSS:
        raise InputError(source, "width_m/height_m",
                         f"{across:.1f} x {along:.1f} mean diameters is too small for a "
                         f"virtual test", f"use at least {MIN_ACROSS} across and "
                         f"{2 * MIN_ACROSS} along the height")


def _platen_scene(x, y, r, phase, cluster, materials, thickness_m, source, **cluster_kw):
    """The scene with the spheres near the top and bottom edges as bonded platens."""
    depth = PLATEN_DEPTH_DIAMETERS * 2.0 * float(np.mean(r))
    top = np.flatnonzero(y >= y.max() - depth)
    bottom = np.flatnonzero(y <= y.min() + depth)
    phase = np.asarray(phase, np.uint8).copy()
    phase[np.concatenate([top, bottom])] = PHASE_LOAD
    scene = build_scene(x, y, r, phase, cluster, materials=materials, top=top, bottom=bottom,
                        thickness_m=thickness_m, loading_kind="platens", source=source,
                        **cluster_kw)
    scene.mat[scene.kind >= KIND_TOP] = MAT_MATRIX  # bonded platens of the matrix material
    return scene


def lattice_rectangle(width_m, height_m, r_m, materials, *, thickness_m=None) -> Rectangle:
    """A rectangle of a regular triangular lattice of equal, touching spheres.

    Columns run along y (bonds at 90 and +-30 degrees, the case of
    :func:`ctdem.calibrate.closedform.triangular_strengths`), so the free sides are straight
    columns of touching spheres: with rows along x the sides would be zigzag, and their edge
    spheres, held by one inclined bond up and one down, overload their horizontal bond
    (measured on 12 x 36 spheres: first breaks at the sides at 0.9 of the closed-form tensile
    strength and 0.5 of the compressive one).  Column ``k`` sits at ``x = k sqrt(3) r``, odd
    columns shifted up by ``r``; every column holds the same number of spheres and owns the
    width ``sqrt(3) r``, so the width returned is ``n_columns sqrt(3) r``.

    Parameters
    ----------
    width_m, height_m : float
        Requested size (m); the lattice takes the nearest whole number of columns and spheres.
    r_m : float
        Sphere radius (spacing ``d = 2 r``).
    materials : Materials
        From :func:`ctdem.dem.scene.materials_from_config`.
    thickness_m : float, optional
        Out-of-plane length L (default the diameter ``2 r``).

    Returns
    -------
    Rectangle

    Raises
    ------
    InputError
        Fewer than :data:`MIN_ACROSS` diameters across or twice that along the height.
    """
    d = 2.0 * r_m
    pitch = math.sqrt(3.0) * r_m
    n_cols = int(round(width_m / pitch))
    n_rows = int(round(height_m / d)) + 1
    source = f"lattice {width_m:g} x {height_m:g} m, r {r_m:g} m"
    _check_size(n_cols * pitch, (n_rows - 1) * d, d, source)
    cols, rows = np.divmod(np.arange(n_rows * n_cols), n_rows)
    x = pitch * cols
    y = d * rows + r_m * (cols % 2)
    r = np.full(x.size, float(r_m))
    scene = _platen_scene(x, y, r, np.ones(x.size), None, materials,
                          d if thickness_m is None else thickness_m, source)
    scene.bond_factor_hint = LATTICE_BOND_FACTOR
    return Rectangle(scene, n_cols * pitch, float(y.max() - y.min()), d, source)


def cut_rectangle(asm, width_m, height_m, materials, *, center=None,
                  source="assembly.h5") -> Rectangle:
    """A rectangle of the spheres of an assembly whose centres lie inside it.

    A cluster cut by the rectangle keeps its members inside (its mass and inertia recomputed
    from them, :func:`ctdem.specimen.cut.subset_assembly`); a cluster member that falls in a
    platen leaves its cluster (the platen moves it rigidly anyway), the rest of the cluster
    stays one body.

    Parameters
    ----------
    asm : Assembly
        From :func:`ctdem.formats.assembly.read_assembly`.
    width_m, height_m : float
        Size of the rectangle (m).
    materials : Materials
    center : (float, float), optional
        Centre of the rectangle (default the centre of the spheres' bounding box).
    source : str
        Name of the assembly, for messages.

    Returns
    -------
    Rectangle
        ``width_m`` is the rectangle's width; L is the assembly's thickness.

    Raises
    ------
    InputError
        The rectangle does not fit in the assembly, or is too small (:data:`MIN_ACROSS`).
    """
    from ctdem.specimen.cut import subset_assembly

    if center is None:
        center = (0.5 * (asm.x.min() + asm.x.max()), 0.5 * (asm.y.min() + asm.y.max()))
    cx, cy = center
    if (cx - 0.5 * width_m < asm.x.min() - asm.r.max() or cx + 0.5 * width_m > asm.x.max()
            + asm.r.max() or cy - 0.5 * height_m < asm.y.min() - asm.r.max()
            or cy + 0.5 * height_m > asm.y.max() + asm.r.max()):
        raise InputError(source, "width_m/height_m", "the rectangle does not fit in the "
                         "assembly", "use a smaller rectangle")
    _check_size(width_m, height_m, 2.0 * float(np.mean(asm.r)), source)
    keep = np.flatnonzero((np.abs(asm.x - cx) <= 0.5 * width_m)
                          & (np.abs(asm.y - cy) <= 0.5 * height_m))
    depth = PLATEN_DEPTH_DIAMETERS * 2.0 * float(np.mean(asm.r[keep]))
    y = asm.y[keep]
    in_platen = (y >= y.max() - depth) | (y <= y.min() + depth)
    asm = dataclasses.replace(asm, cluster=asm.cluster.copy())
    asm.cluster[keep[in_platen]] = -1
    sub = subset_assembly(asm, keep, shift=(cx - 0.5 * width_m, cy - 0.5 * height_m))
    clustered = sub.cluster.size and sub.cluster.max() >= 0
    cluster_kw = {}
    if clustered:
        cluster_kw = {"cluster_mass": sub.cluster_mass, "cluster_inertia": sub.cluster_inertia,
                      "cluster_x": sub.cluster_x, "cluster_y": sub.cluster_y,
                      "file_density_kg_m3": sub.density}
    scene = _platen_scene(sub.x, sub.y, sub.r, sub.phase, sub.cluster.astype(np.int64),
                          materials, sub.thickness, source, **cluster_kw)
    scene.bond_factor_hint = 1.0 + float(sub.attrs.get("bond_tolerance", 0.0))
    return Rectangle(scene, float(width_m), float(sub.y.max() - sub.y.min()), None, source)
