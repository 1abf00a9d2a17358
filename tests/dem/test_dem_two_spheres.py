"""Two spheres against closed-form answers: period, breaks, friction, fresh contacts."""

import math

import numpy as np
import pytest

from ctdem.dem.layout import SC_REMOVED_SHEAR_BAND, SC_REMOVED_SHEAR_REST
from dem_helpers import make_state, two_spheres

TANPHI = math.tan(math.radians(18.0))


def _crossings(t, s):
    """Times of downward zero crossings of s(t), linearly interpolated."""
    idx = np.flatnonzero((s[:-1] > 0) & (s[1:] <= 0))
    return t[idx] + (t[idx + 1] - t[idx]) * s[idx] / (s[idx] - s[idx + 1])


@pytest.mark.parametrize("r2", [1e-3, 0.6e-3])
def test_period_of_normal_oscillation(r2):
    scene = two_spheres(1e-3, r2)
    kn = 15e9 * 2 * 1e-3 * r2 / (1e-3 + r2)
    meff = scene.m[0] * scene.m[1] / (scene.m[0] + scene.m[1])
    period = 2 * math.pi * math.sqrt(meff / kn)
    state = make_state(scene, dt=period / 400)
    assert state.bonds["kn"][0] == pytest.approx(kn, rel=1e-12)
    state.p["vx"][0] = 1e-4 * scene.m[1] / (scene.m[0] + scene.m[1])
    state.p["vx"][1] = -1e-4 * scene.m[0] / (scene.m[0] + scene.m[1])
    t, s = [], []
    for _ in range(2400):
        state.run(1)
        t.append(state.t)
        s.append(state.p["x"][1] - state.p["x"][0] - 1e-3 - r2)
    cross = _crossings(np.array(t), np.array(s))
    measured = np.mean(np.diff(cross))
    assert abs(measured / period - 1) < 1e-3


def _pull(state, v, steps, axis="vx"):
    """Move sphere 1 with a constant relative velocity (sphere masses made huge)."""
    state.scene.m[:] = 1e30
    state.scene.inertia[:] = 1e30
    state.p[axis][1] = v
    fn, mode = [], []
    for _ in range(steps):
        state.run(1)
        fn.append(state.inter["fn"][0])
        mode.append(int(state.bonds["break_mode"][0]))
        if mode[-1]:
            break
    return np.array(fn), np.array(mode)


@pytest.mark.parametrize("yade_compat, capacity", [(False, "radius_squared"),
                                                  (True, "radius_squared"),
                                                  (False, "radius_length"),
                                                  (False, "radius_mean_squared")])
def test_tensile_break_exactly_at_the_bond_capacity(yade_compat, capacity):
    """T min(R)^2 (the paper's), T min(R) L (material.bond_capacity radius_length) or
    T Rm^2 with Rm the mean radius (radius_mean_squared)."""
    r1, r2 = 1e-3, 0.6e-3
    scene = two_spheres(r1, r2, bond_capacity=capacity)
    state = make_state(scene, dt=1e-8, yade_compat=yade_compat)
    L = scene.thickness_m
    an = 25e6 * {"radius_squared": r2 * r2, "radius_length": r2 * L,
                 "radius_mean_squared": ((r1 + r2) / 2) ** 2}[capacity]
    assert state.bonds["tensile_strength"][0] == pytest.approx(an, rel=1e-12)
    assert state.bonds["shear_cohesion"][0] == pytest.approx(an * 140 / 25, rel=1e-12)
    kn = state.bonds["kn"][0]
    dstep = an / kn / 2000  # 2000 steps to the break
    fn, mode = _pull(state, dstep / 1e-8, 3000)
    assert mode[-1] == 1
    assert state.bonds["break_step"][0] == len(fn) - 1
    tension = -fn[:-1]
    assert tension.max() <= an
    assert tension.max() > an - 1.01 * kn * dstep  # the last intact step is one increment short
    # trial force of the break step exceeds the strength (positions are those of that step)
    d = state.p["x"][1] - state.p["x"][0] - dstep
    assert -kn * (r1 + r2 - d - state.bonds["u0"][0]) > an
    assert fn[-1] == 0.0  # no force in the break step
    state.run(50)
    assert state.inter["fn"][0] == 0.0 and state.bonds["break_mode"][0] == 1


def test_shear_break_at_C_R2_plus_Fn_tanphi_then_friction_cap():
    r = 1e-3
    scene = two_spheres(r, r)
    state = make_state(scene, dt=1e-8)
    kn, ks = state.bonds["kn"][0], state.bonds["ks"][0]
    preload = 40.0  # N of compression: u0 lowered so the bond starts compressed
    state.inter["u0"][0] -= preload / kn
    state.bonds["u0"][0] = state.inter["u0"][0]
    cap = 140e6 * r ** 2 + preload * TANPHI
    v = cap / ks / 4000 / 1e-8  # 4000 steps to the break
    state.scene.m[:] = 1e30
    state.scene.inertia[:] = 1e30
    state.p["vy"][1] = v
    hist = []
    while state.bonds["break_mode"][0] == 0 and state.step < 8000:
        state.run(1)
        hist.append((state.inter["fn"][0], math.hypot(state.inter["fsx"][0],
                                                      state.inter["fsy"][0])))
    assert state.bonds["break_mode"][0] == 2
    fn_prev, fs_prev = hist[-2]
    cap_prev = 140e6 * r ** 2 + fn_prev * TANPHI
    assert fs_prev <= cap_prev
    assert fs_prev > cap_prev * (1 - 2.0 / 4000)
    assert fn_prev > 0.5 * preload  # still compressed: the friction part counts
    # in the break step and after: the friction cap max(0, Fn tanphi)
    fn_b, fs_b = hist[-1]
    assert fs_b == pytest.approx(fn_b * TANPHI, rel=1e-12)
    for _ in range(200):
        state.run(1)
        fs = math.hypot(state.inter["fsx"][0], state.inter["fsy"][0])
        assert fs == pytest.approx(state.inter["fn"][0] * TANPHI, rel=1e-12)
    # the energy released at the break is booked as removed (shear)
    removed = state.sc[SC_REMOVED_SHEAR_BAND] + state.sc[SC_REMOVED_SHEAR_REST]
    assert removed == pytest.approx(0.5 * (fs_prev ** 2 - (fn_b * TANPHI) ** 2) / ks, rel=2e-3)


def test_shear_break_under_tension_zeroes_the_normal_force():
    r = 1e-3
    scene = two_spheres(r, r)
    state = make_state(scene, dt=1e-8)
    kn = state.bonds["kn"][0]
    state.inter["u0"][0] += 5.0 / kn  # 5 N of tension, below T r^2 = 25 N
    state.scene.m[:] = 1e30
    state.scene.inertia[:] = 1e30
    state.p["vy"][1] = 1.0
    while state.bonds["break_mode"][0] == 0 and state.step < 20000:
        state.run(1)
    assert state.bonds["break_mode"][0] == 2
    assert state.inter["fn"][0] == 0.0
    assert state.inter["fsx"][0] == 0.0 and state.inter["fsy"][0] == 0.0


def test_no_rebonding_after_a_break():
    r = 1e-3
    scene = two_spheres(r, r)
    state = make_state(scene, dt=1e-8, yade_compat=True)
    state.scene.m[:] = 1e30
    state.scene.inertia[:] = 1e30
    state.p["vx"][1] = 2.0
    state.run(3000)  # 6e-5 m apart: broken
    assert state.bonds["break_mode"][0] == 1 and state.inter["state"][0] == 0
    state.p["vx"][1] = -2.0
    state.run(3100)  # back into overlap: a fresh frictional contact
    assert state.inter["state"][0] == 1 and state.inter["bond"][0] == -1
    assert state.inter["an"][0] == 0.0 and state.inter["fn"][0] > 0
    state.p["vx"][1] = 2.0
    fns = []
    for _ in range(400):
        state.run(1)
        fns.append(state.inter["fn"][0])
    assert min(fns) >= 0.0  # never carries tension
    assert state.inter["state"][0] == 0


def test_fresh_contact_gets_its_first_increment():
    r = 1e-3
    scene = two_spheres(r, r, gap=1e-7)
    state = make_state(scene, dt=1e-8, tolerance=1.0)
    assert state.bonds["i"].size == 0 and state.inter["state"][0] == 0
    state.scene.m[:] = 1e30
    state.scene.inertia[:] = 1e30
    state.p["vx"][1] = -20.0  # closes the gap in 0.5 steps
    state.p["vy"][1] = 3.0
    state.p["w"][0] = 50.0
    state.run(1)
    assert state.inter["state"][0] == 0
    x1, y1 = state.p["x"][1], state.p["y"][1]
    state.run(1)
    assert state.inter["state"][0] == 1
    d = math.hypot(x1, y1)
    nx, ny = x1 / d, y1 / d
    alpha = 2 * r / d
    rw = r * 50.0
    rvx = alpha * (-20.0) + rw * ny
    rvy = alpha * 3.0 - rw * nx
    vn = nx * rvx + ny * rvy
    ks = state.inter["ks"][0]
    expect = (-ks * (rvx - vn * nx) * 1e-8, -ks * (rvy - vn * ny) * 1e-8)
    assert state.inter["fsx"][0] == pytest.approx(expect[0], rel=1e-12)
    assert state.inter["fsy"][0] == pytest.approx(expect[1], rel=1e-12)
    assert state.inter["fsy"][0] != 0.0


def test_stored_shear_force_rotates_to_first_order():
    r = 1e-3
    scene = two_spheres(r, r)
    state = make_state(scene, dt=1e-8)
    state.scene.m[:] = 1e30
    state.scene.inertia[:] = 1e30
    fx0, fy0 = 0.3, 2.0
    state.inter["fsx"][0] = fx0
    state.inter["fsy"][0] = fy0
    angle = 1e-3
    state.p["x"][1] = 2 * r * math.cos(angle)
    state.p["y"][1] = 2 * r * math.sin(angle)
    state.run(1)
    s = 1.0 * math.sin(angle)  # n_old = (1, 0), n_new = (cos, sin)
    assert state.inter["fsx"][0] == pytest.approx(fx0 - s * fy0, rel=1e-12)
    assert state.inter["fsy"][0] == pytest.approx(fy0 + s * fx0, rel=1e-12)
    # not renormalised: the norm grows by (1 + s^2)^(1/2)
    norm = math.hypot(state.inter["fsx"][0], state.inter["fsy"][0])
    assert norm / math.hypot(fx0, fy0) == pytest.approx(math.sqrt(1 + s * s), rel=1e-12)
