"""Critical time step: exact for two spheres, refused above, stable at 0.95 of it."""

import math

import numpy as np
import pytest

from ctdem.dem.layout import SC_DT
from ctdem.dem.timestep import check_dt, critical_dt
from ctdem.errors import InputError
from dem_helpers import hex_lattice, make_state, two_spheres


def _amplitude_growth(factor, steps=80):
    scene = two_spheres(matrix_T_MPa=10000.0, matrix_C_MPa=10000.0)
    state = make_state(scene, dt=1.0)
    crit = critical_dt(scene, state.inter, state.p["x"], state.p["y"], include_kr=False)
    state.sc[SC_DT] = factor * crit
    state.p["vx"][0] = 1e-6
    state.p["vx"][1] = -1e-6
    amp = []
    for _ in range(steps):
        state.run(1)
        amp.append(abs(state.p["x"][1] - state.p["x"][0] - 2e-3))
    return max(amp[: steps // 4]), max(amp[-steps // 4:]), crit


def test_two_sphere_estimate_is_the_leapfrog_limit():
    scene = two_spheres()
    state = make_state(scene, dt=1.0)
    kn = state.bonds["kn"][0]
    crit = critical_dt(scene, state.inter, state.p["x"], state.p["y"], include_kr=False)
    assert crit == pytest.approx(2 * math.sqrt(scene.m[0] / 2 / kn), rel=1e-12)
    # YADE's kr term makes rotation the controlling mode: smaller step
    with_kr = critical_dt(scene, state.inter, state.p["x"], state.p["y"], include_kr=True)
    assert with_kr == pytest.approx(crit * math.sqrt(2 / 3), rel=1e-12)


def test_stable_at_095_unstable_at_105():
    early, late, _ = _amplitude_growth(0.95, steps=4000)
    assert late < 1.1 * early  # bounded (sampled maxima of a fast oscillation)
    early, late, _ = _amplitude_growth(1.05)
    assert late > 1e3 * early


def test_dt_above_critical_is_refused():
    with pytest.raises(InputError, match="above the critical step"):
        check_dt(1.01e-7, 1e-7)
    check_dt(0.95e-7, 1e-7)


def test_bonded_stress_free_lattice_gets_its_bond_stiffness():
    scene = hex_lattice(5, 5)
    state = make_state(scene, dt=1.0, tolerance=1.05)
    assert np.all(state.inter["fn"] == 0)  # stress-free: YADE would fall back to P-wave
    crit = critical_dt(scene, state.inter, state.p["x"], state.p["y"], include_kr=False)
    kn = state.bonds["kn"][0]
    # an inner sphere has 6 bonds: K = 3 (kn + ks) in x and y
    expect = math.sqrt(2) * math.sqrt(scene.m[0] / (3 * (kn + 0.2 * kn)))
    assert crit == pytest.approx(expect, rel=1e-9)
