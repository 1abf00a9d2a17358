"""Rigid clusters: mass and inertia of the union of member spheres, and the grain fill."""

import numpy as np
import pytest

from ctdem.pack.clusters import cluster_properties, grain_spheres

RHO = 2600.0


def sphere(r):
    m = RHO * 4 / 3 * np.pi * r**3
    return m, 0.4 * m * r**2


def test_single_sphere_matches_closed_form():
    m0, i0 = sphere(0.5e-3)
    m, inertia, cx, cy = cluster_properties([1e-3], [-2e-3], [0.5e-3], RHO)
    assert m == pytest.approx(m0, rel=2e-3)
    assert inertia == pytest.approx(i0, rel=5e-3)
    assert (cx, cy) == pytest.approx((1e-3, -2e-3), abs=1e-9)


def test_disjoint_spheres_union_equals_yade_sum_with_parallel_axis():
    x, y, r = [0.0, 3e-3], [0.0, 0.0], [0.5e-3, 1e-3]
    union = cluster_properties(x, y, r, RHO)
    summed = cluster_properties(x, y, r, RHO, rule="yade_sum")
    m1, i1 = sphere(0.5e-3)
    m2, i2 = sphere(1e-3)
    cx = 3e-3 * m2 / (m1 + m2)
    expected_i = i1 + i2 + m1 * cx**2 + m2 * (3e-3 - cx) ** 2
    assert summed[0] == pytest.approx(m1 + m2, rel=1e-12)
    assert summed[1] == pytest.approx(expected_i, rel=1e-12)
    assert union[0] == pytest.approx(summed[0], rel=3e-3)
    assert union[1] == pytest.approx(summed[1], rel=3e-3)
    assert union[2] == pytest.approx(cx, abs=1e-6)


def test_overlap_is_counted_once_in_the_union_and_twice_by_yade():
    r = 0.5e-3
    m0, i0 = sphere(r)
    union = cluster_properties([0.0, 0.0], [0.0, 0.0], [r, r], RHO)
    summed = cluster_properties([0.0, 0.0], [0.0, 0.0], [r, r], RHO, rule="yade_sum")
    assert union[0] == pytest.approx(m0, rel=2e-3)
    assert summed[0] == pytest.approx(2 * m0, rel=1e-12)
    # half-overlapping pair: lens volume of two spheres at distance d = r
    d = r
    lens = np.pi * (4 * r + d) * (2 * r - d) ** 2 / 12
    half = cluster_properties([0.0, d], [0.0, 0.0], [r, r], RHO)
    assert half[0] == pytest.approx(RHO * (2 * 4 / 3 * np.pi * r**3 - lens), rel=3e-3)


def test_grain_fill_follows_an_ellipse_outline():
    p, rc = 0.2e-3, 0.5e-3
    rr, cc = np.mgrid[0:80, 0:80]
    a, b = 30.0, 18.0
    mask = ((rr - 40) / b) ** 2 + ((cc - 40) / a) ** 2 < 1
    x, y = grain_spheres(mask, p, rc)
    assert x.size > 50
    # the outline: points on the ellipse, in model coordinates (origin lower-left)
    t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    ex = (40 + 0.5 + a * np.cos(t)) * p
    ey = (80 - 40 - 0.5 + b * np.sin(t)) * p
    gap = np.min(np.hypot(ex[:, None] - x[None], ey[:, None] - y[None]), axis=1) - rc
    assert np.max(np.abs(gap)) <= rc  # within half a sphere (its radius)
    assert np.percentile(np.abs(gap), 95) <= 0.5 * rc
    # every centre inside the grain, every sphere inside but for a pixel
    cols = (x / p - 0.5).round().astype(int)
    rows = (80 - y / p - 0.5).round().astype(int)
    assert mask[rows, cols].all()
    # the inside is filled: the union covers the grain's area within 8 %
    area = mask.sum() * p * p
    gx, gy = np.meshgrid((np.arange(80) + 0.5) * p, (80 - np.arange(80) - 0.5) * p)
    covered = np.zeros(mask.shape, bool)
    for xi, yi in zip(x, y):
        covered |= (gx - xi) ** 2 + (gy - yi) ** 2 <= rc**2
    assert (covered & mask).sum() * p * p == pytest.approx(area, rel=0.08)
