"""Synthetic phase maps with known grains and voids, written per docs/file-formats.md."""

from __future__ import annotations

import numpy as np

from ctdem.formats import hdf5


def ellipse_map(rows=100, cols=100, pixel_size=0.2e-3, seed=3, n_grains=6, n_voids=2):
    """A phase map of elliptical grains (labels 1..K) and round voids in matrix."""
    rng = np.random.default_rng(seed)
    phase = np.ones((rows, cols), np.uint8)
    label = np.zeros((rows, cols), np.int32)
    rr, cc = np.mgrid[0:rows, 0:cols]
    k = 0
    for _ in range(500):
        a = rng.uniform(8, 18)
        b = a * rng.uniform(0.5, 1.0)
        th = rng.uniform(0, np.pi)
        r0, c0 = rng.uniform(0, rows), rng.uniform(0, cols)
        u = ((rr - r0) * np.cos(th) + (cc - c0) * np.sin(th)) / a
        v = (-(rr - r0) * np.sin(th) + (cc - c0) * np.cos(th)) / b
        if (label[np.hypot(u, v) < 1.4] > 0).any():
            continue
        k += 1
        label[u * u + v * v < 1] = k
        if k == n_grains:
            break
    phase[label > 0] = 2
    for _ in range(n_voids):
        r0, c0 = rng.uniform(10, rows - 10), rng.uniform(10, cols - 10)
        m = ((rr - r0) ** 2 + (cc - c0) ** 2 < rng.uniform(4, 7) ** 2) & (phase == 1)
        phase[m] = 0
    return phase, label, pixel_size


def write_phases(path, phase, label, pixel_size, units="label", drop=None):
    """Write a phases.h5; ``units`` and ``drop`` (a dataset name) make broken files."""
    datasets = {"phase": (phase, units), "aggregate_label": (label, units)}
    if drop:
        datasets.pop(drop)
    hdf5.write_h5(path, datasets, {"pixel_size_m": pixel_size, "pixel_size_is_assumption": False,
                                 "source_image": "synthetic", "slice": -1})
    return path
