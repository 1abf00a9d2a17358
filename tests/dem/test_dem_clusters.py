"""Rigid clusters: angular momentum of a free cluster; a struck cluster is a rigid body."""

import math

import numpy as np
import pytest

from ctdem.codes import KIND_FREE
from ctdem.dem.scene import build_scene
from dem_helpers import make_state, materials

R = 1e-3


def _cluster_scene(extra=()):
    """Three overlapping aggregate spheres as one cluster, plus free matrix spheres."""
    xs = [0.0, 1.6 * R, 0.7 * R] + [e[0] for e in extra]
    ys = [0.0, 0.2 * R, 1.5 * R] + [e[1] for e in extra]
    rs = [R, R, 0.8 * R] + [e[2] for e in extra]
    phase = [2, 2, 2] + [1] * len(extra)
    cluster = [0, 0, 0] + [-1] * len(extra)
    return build_scene(xs, ys, rs, phase, cluster, materials=materials())


def _momenta(state):
    s = state.scene
    c = state.c
    free = s.kind == KIND_FREE
    px = np.sum(s.m[free] * state.p["vx"][free]) + np.sum(s.cl_m * c["cvx"])
    py = np.sum(s.m[free] * state.p["vy"][free]) + np.sum(s.cl_m * c["cvy"])
    lz = np.sum(s.inertia[free] * state.p["w"][free]
                + s.m[free] * (state.p["x"][free] * state.p["vy"][free]
                               - state.p["y"][free] * state.p["vx"][free]))
    lz += np.sum(s.cl_inertia * c["cw"] + s.cl_m * (c["cx"] * c["cvy"] - c["cy"] * c["cvx"]))
    return px, py, lz


def test_cluster_mass_and_inertia_as_yade():
    scene = _cluster_scene()
    m = 2600 * 4 / 3 * math.pi * np.array([R, R, 0.8 * R]) ** 3
    assert scene.cl_m[0] == pytest.approx(m.sum(), rel=1e-12)
    cx = np.sum(m * np.array([0.0, 1.6 * R, 0.7 * R])) / m.sum()
    cy = np.sum(m * np.array([0.0, 0.2 * R, 1.5 * R])) / m.sum()
    rho2 = (np.array([0.0, 1.6 * R, 0.7 * R]) - cx) ** 2 + (np.array([0, 0.2 * R, 1.5 * R]) - cy) ** 2
    inertia = np.sum(0.4 * m * np.array([R, R, 0.8 * R]) ** 2 + m * rho2)
    assert scene.cl_inertia[0] == pytest.approx(inertia, rel=1e-12)


def test_free_cluster_keeps_angular_momentum_and_shape():
    scene = _cluster_scene()
    state = make_state(scene, dt=1e-7, damping=0.08)
    assert state.bonds["i"].size == 0  # members of one cluster never interact
    state.c["cw"][0] = 300.0
    state.c["cvx"][0] = 0.2
    _, _, l0 = _momenta(state)
    d01 = math.hypot(scene.x[1] - scene.x[0], scene.y[1] - scene.y[0])
    state.run(20000)
    _, _, l1 = _momenta(state)
    assert l1 == pytest.approx(l0, rel=1e-12)
    assert state.c["cth"][0] == pytest.approx(300.0 * 20000 * 1e-7, rel=1e-9)
    x, y = state.p["x"], state.p["y"]
    assert math.hypot(x[1] - x[0], y[1] - y[0]) == pytest.approx(d01, rel=1e-12)


def test_struck_cluster_moves_as_the_equivalent_rigid_body():
    # a sphere hits member 0 head-on along the line through the centroid: no torque about it
    probe = _cluster_scene()
    cx, cy = probe.cl_x[0], probe.cl_y[0]
    ux, uy = -cx, -cy  # from the centroid to member 0 (at the origin)
    norm = math.hypot(ux, uy)
    ux, uy = ux / norm, uy / norm
    gap = 2e-6
    sx, sy = (2 * R + gap) * ux, (2 * R + gap) * uy
    scene = _cluster_scene(extra=[(sx, sy, R)])
    state = make_state(scene, dt=2e-8, tolerance=1.0)
    assert state.bonds["i"].size == 0
    v = 0.5
    state.p["vx"][3] = -v * ux
    state.p["vy"][3] = -v * uy
    p0 = _momenta(state)
    state.run(6000)
    p1 = _momenta(state)
    assert p1[0] == pytest.approx(p0[0], rel=1e-9, abs=1e-15)
    assert p1[1] == pytest.approx(p0[1], rel=1e-9, abs=1e-15)
    assert p1[2] == pytest.approx(p0[2], rel=1e-6, abs=1e-18)
    vc = math.hypot(state.c["cvx"][0], state.c["cvy"][0])
    assert vc > 0.1 * v
    assert abs(state.c["cw"][0]) < 1e-6 * vc / R  # no spin from a central impact
    # the equivalent rigid body: one sphere with the cluster's mass where member 0 sits
    eq = build_scene([0.0, sx], [0.0, sy], [R, R], [2, 1], materials=materials())
    eq.m[0] = scene.cl_m[0]
    eq.inertia[0] = scene.cl_inertia[0]
    es = make_state(eq, dt=2e-8, tolerance=1.0)
    es.p["vx"][1] = -v * ux
    es.p["vy"][1] = -v * uy
    es.run(6000)
    assert state.c["cvx"][0] == pytest.approx(es.p["vx"][0], rel=1e-9)
    assert state.c["cvy"][0] == pytest.approx(es.p["vy"][0], rel=1e-9)
    assert state.p["vx"][3] == pytest.approx(es.p["vx"][1], rel=1e-9)


def test_off_centre_strike_conserves_momenta():
    scene = _cluster_scene(extra=[(-2 * R - 1e-6, 0.5 * R, R)])
    state = make_state(scene, dt=2e-8, tolerance=1.0)
    state.p["vx"][3] = 0.5
    p0 = _momenta(state)
    state.run(8000)
    p1 = _momenta(state)
    assert abs(state.c["cw"][0]) > 1.0  # it spins
    assert p1[0] == pytest.approx(p0[0], rel=1e-9)
    assert p1[2] == pytest.approx(p0[2], rel=1e-4, abs=1e-16)
