"""Synthetic Brazilian discs for tests and benchmarks (no CT slice, no packing stage).

A hexagonal lattice of spacing ``2 r`` cut to a disc, radii ``r (1 + jitter U(0, 1))``
so that neighbours overlap a little (bonded with their own u0), optionally some
rigid clusters (hexagonal patches of aggregate spheres), a loading rod sphere on top
and bottom touching the disc, and a CMOD gauge of two areas at mid-height.  Also a
writer of the specimen-file contract, so the CLI can run on it.
"""

from __future__ import annotations

import math

import numpy as np

from ctdem.dem.scene import build_scene
from ctdem.formats.hdf5 import write_h5

__all__ = ["lattice_disc", "write_specimen"]


def lattice_disc(diameter_m, r_m, materials, *, jitter=0.1, seed=0, rod_radius_m=None,
                 clusters=0, cluster_radius_m=None, thickness_m=1e-3):
    """A lattice disc with loading rods and a CMOD gauge.

    Parameters
    ----------
    diameter_m : float
        Disc diameter.
    r_m : float
        Lattice radius (spacing ``2 r``).
    materials : Materials
    jitter : float
        Radii are ``r (1 + jitter U(0, 1))``.
    seed : int
        Random seed of the radii and cluster centres.
    rod_radius_m : float, optional
        Radius of the loading spheres (default ``D / 2``).
    clusters : int
        Number of aggregate clusters (hexagonal patches).
    cluster_radius_m : float, optional
        Patch radius (default ``3 r``).

    Returns
    -------
    Scene
    """
    rng = np.random.default_rng(seed)
    R = 0.5 * diameter_m
    dy = math.sqrt(3.0) * r_m
    rows = int(R / dy) + 1
    rows += rows % 2  # even: the top and bottom rows have a sphere on x = 0
    cols = int(R / (2 * r_m)) + 2
    xs, ys = [], []
    for row in range(-rows, rows + 1):
        off = r_m if row % 2 else 0.0
        for col in range(-cols, cols + 1):
            x = 2 * r_m * col + off
            y = dy * row
            if x * x + y * y <= (R - r_m) ** 2:
                xs.append(x)
                ys.append(y)
    x = np.array(xs)
    y = np.array(ys)
    r = r_m * (1 + jitter * rng.uniform(0.0, 1.0, x.size))
    phase = np.ones(x.size, np.uint8)
    cluster = np.full(x.size, -1, np.int64)
    if clusters:
        cr = cluster_radius_m or 3 * r_m
        placed = 0
        for _ in range(50 * clusters):
            if placed == clusters:
                break
            cx, cy = rng.uniform(-0.6 * R, 0.6 * R, 2)
            sel = (np.hypot(x - cx, y - cy) <= cr) & (cluster < 0)
            if np.count_nonzero(sel) < 3 or np.any(
                    (np.hypot(x - cx, y - cy) <= cr + 2.5 * r_m) & (cluster >= 0)):
                continue
            cluster[sel] = placed
            phase[sel] = 2
            r[sel] = r_m
            placed += 1
    # the loading rods sit on the spheres of the highest and lowest rows nearest x = 0
    top_i = int(np.lexsort((np.abs(x), -np.round(y / dy)))[0])
    bot_i = int(np.lexsort((np.abs(x), np.round(y / dy)))[0])
    r[[top_i, bot_i]] = r_m
    rod = rod_radius_m or R
    yt = y[top_i] + r[top_i] + rod
    yb = y[bot_i] - r[bot_i] - rod
    x = np.concatenate([x, [x[top_i], x[bot_i]]])
    y = np.concatenate([y, [yt, yb]])
    r = np.concatenate([r, [rod, rod]])
    phase = np.concatenate([phase, [3, 3]]).astype(np.uint8)
    cluster = np.concatenate([cluster, [-1, -1]])
    n = x.size
    top, bottom = [n - 2], [n - 1]
    spec = np.arange(n - 2)
    mid = np.abs(y[spec]) < 0.15 * diameter_m
    left = spec[mid & (x[spec] < -0.3 * diameter_m)]
    right = spec[mid & (x[spec] > 0.3 * diameter_m)]
    return build_scene(x, y, r, phase, cluster, materials=materials, top=top, bottom=bottom,
                       cmod_left=left, cmod_right=right, diameter_m=diameter_m,
                       thickness_m=thickness_m, loading_kind="rod", source="lattice_disc")


def write_specimen(path, scene, density_kg_m3=2600.0):
    """Write ``scene`` as a specimen file of docs/file-formats.md."""
    ds = {
        "particles/x": (scene.x, "m"), "particles/y": (scene.y, "m"),
        "particles/r": (scene.r, "m"), "particles/phase": (scene.phase, "label"),
        "particles/cluster": (scene.cluster.astype(np.int32), "label"),
        "clusters/mass": (scene.cl_m, "kg"), "clusters/inertia": (scene.cl_inertia, "kg m^2"),
        "clusters/x": (scene.cl_x, "m"), "clusters/y": (scene.cl_y, "m"),
        "loading/top": (scene.top, "1"), "loading/bottom": (scene.bottom, "1"),
        "cmod/left": (scene.cmod_left, "1"), "cmod/right": (scene.cmod_right, "1"),
    }
    gauge = float(np.mean(scene.x[scene.cmod_right]) - np.mean(scene.x[scene.cmod_left])) \
        if scene.cmod_left.size else 0.0
    attrs = {"density_kg_m3": density_kg_m3, "thickness_m": scene.thickness_m,
             "diameter_m": scene.diameter_m, "clusters/density_kg_m3": density_kg_m3,
             "clusters/mass_rule": "yade_sum", "loading/kind": scene.loading_kind,
             "loading/stiffness_factor": 10.0, "cmod/kind": "areas",
             "cmod/gauge_length_m": gauge}
    return write_h5(path, ds, attrs)
