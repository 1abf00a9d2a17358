"""Elastic Brazilian disc: centre stress 2P/(pi D L), a rate-independent stiffness and the
closed-form shortening of its loaded diameter."""

import numpy as np
import pytest

from ctdem.analysis.elastic_disc import axis_shortening
from ctdem.calibrate.closedform import triangular_elastic_constants
from ctdem.codes import KIND_FREE
from ctdem.config import validate_config
from ctdem.dem.driver import prepare
from ctdem.dem.layout import SC_P
from ctdem.dem.loading import top_displacement
from ctdem.dem.scene import materials_from_config
from ctdem.dem.stress import love_weber
from ctdem.dem.synthetic import lattice_disc

D = 0.02


def _load(velocity, v_end, diameter_m=D):
    cfg = validate_config({"material": {"matrix_T_MPa": 10000.0, "matrix_C_MPa": 10000.0},
                           "dem": {"control": "velocity", "velocity_m_s": velocity}})
    scene = lattice_disc(diameter_m, 0.5e-3, materials_from_config(cfg["material"]), jitter=0.02,
                         seed=1)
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


def _interior_modulus_over_lattice_e(state, rho):
    """E the diameter's shortening between the spheres near y = +-rho R reads through the
    elastic disc's closed form, over the triangular lattice's own E (kn, ks of its bonds)."""
    s = state.scene
    free = s.kind == KIND_FREE
    x, y, uy = s.x[free], s.y[free], (state.p["y"] - s.y)[free]
    R = 0.5 * s.diameter_m
    ends = []
    for side in (-1.0, 1.0):
        near = (np.abs(x) < 0.1 * R) & (np.abs(y - side * rho * R) < max(1e-3, 0.06 * R))
        ends.append((uy[near].mean(), y[near].mean() / R))
    (u_low, at_low), (u_high, at_high) = ends
    lattice = triangular_elastic_constants(state.bonds["kn"].mean(), state.bonds["ks"].mean(),
                                           s.thickness_m)
    sigma = 2.0 * float(state.sc[SC_P]) / (np.pi * s.diameter_m * s.thickness_m)
    g = axis_shortening(at_high, 0.02, lattice["nu"], rho_low=at_low)  # b: the rod's few spheres
    return sigma * g / ((u_low - u_high) / s.diameter_m) / lattice["E_Pa"]


def test_the_loaded_diameter_shortens_as_the_elastic_disc_of_the_lattice_modulus(loaded):
    # Hondros's disc (ctdem.analysis.elastic_disc.axis_shortening) with the triangular
    # lattice's E and nu (ctdem.calibrate.closedform) predicts the shortening between
    # interior points of the loaded diameter, whatever the loader's width there (g moves by
    # 0.2 % from b/D 0.02 to 0.1 at rho 0.5).  A discrete disc approaches the continuum as
    # R / r grows: measured 0.87-0.90 of the lattice's E at R/r = 20 and 0.975-0.978 at
    # R/r = 40 (0.985-0.986 at 80), deterministic and elastic (no bond breaks), so 5 % at 40
    # and a halved error from 20 to 40 hold on any CPU.
    small, _, _ = loaded
    large, _, _ = _load(0.02, 1e-3 * 2 * D, diameter_m=2 * D)
    for rho in (0.3, 0.5):
        coarse = _interior_modulus_over_lattice_e(small, rho)
        fine = _interior_modulus_over_lattice_e(large, rho)
        assert fine == pytest.approx(1.0, abs=0.05)
        assert abs(1.0 - fine) < 0.5 * abs(1.0 - coarse)
