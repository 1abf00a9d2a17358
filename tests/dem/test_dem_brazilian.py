"""Elastic Brazilian disc: centre stress 2P/(pi D L) and a rate-independent stiffness."""

import numpy as np
import pytest

from ctdem.config import validate_config
from ctdem.dem.driver import prepare
from ctdem.dem.layout import SC_P
from ctdem.dem.loading import top_displacement
from ctdem.dem.scene import materials_from_config
from ctdem.dem.stress import love_weber
from ctdem.dem.synthetic import lattice_disc

D = 0.02


def _load(velocity, v_end):
    cfg = validate_config({"material": {"matrix_T_MPa": 10000.0, "matrix_C_MPa": 10000.0},
                           "dem": {"control": "velocity", "velocity_m_s": velocity}})
    scene = lattice_disc(D, 0.5e-3, materials_from_config(cfg["material"]), jitter=0.02, seed=1)
    state = prepare(scene, cfg)
    v, P = [], []
    while top_displacement(state) < v_end:
        state.run(200)
        v.append(top_displacement(state))
        P.append(float(state.sc[SC_P]))
    assert np.count_nonzero(state.bonds["break_mode"]) == 0
    return state, np.array(v), np.array(P)


@pytest.fixture(scope="module")
def loaded():
    return _load(0.02, 20e-6)


def test_centre_stress_is_2P_over_pi_D_L(loaded):
    state, v, P = loaded
    # mean over central circles of radius 0.1-0.2 D (a single circle of a coarse lattice
    # catches particles in or out by chance: +-12 % between neighbouring radii)
    sigma = np.mean([love_weber(state, radius=a * D) for a in (0.1, 0.125, 0.15, 0.175, 0.2)],
                    axis=0)
    expect = 2 * P[-1] / (np.pi * D * state.scene.thickness_m)
    assert P[-1] > 20.0
    assert sigma[0, 0] > 0  # tension across the loaded diameter
    assert sigma[0, 0] == pytest.approx(expect, rel=0.10)
    assert sigma[1, 1] < -2 * expect  # compression along it (elastic: -6P/(pi D L))
    assert abs(sigma[0, 1]) < 0.01 * expect  # symmetric loading: no shear


def test_initial_stiffness_independent_of_rate(loaded):
    _, v1, P1 = loaded
    _, v2, P2 = _load(0.01, 20e-6)

    def stiffness(v, P):
        sel = (v > 8e-6) & (v < 20e-6)
        return np.polyfit(v[sel], P[sel], 1)[0]

    k1, k2 = stiffness(v1, P1), stiffness(v2, P2)
    assert k1 > 0
    assert abs(k2 / k1 - 1) < 0.02
