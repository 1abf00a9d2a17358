"""Virtual tests on a regular triangular lattice against its closed-form constants.

Tolerances: E and nu within 2 %, f_t within 3 %.  Measured on this 14 x 49 lattice (12 x 48
mm, r 0.5 mm, 686 spheres): E -0.9 %, nu +0.2 % (tension and compression), f_t -1.3 %.  The
free sides soften the strip by about 1/N of its width (the edge columns have fewer bonds)
and the quasi-static rate (126 wave transits to the strain scale) adds a fraction of a per
cent; f_t is the first failure of the vertical bonds, which the gauge section reaches a
little before the closed form because the recording samples every 20 steps and the clamped
ends leave a small non-uniformity beyond the grips.
"""

import math

import numpy as np
import pytest

from ctdem.calibrate import (
    lattice_rectangle,
    respond,
    triangular_elastic_constants,
    triangular_strengths,
)
from ctdem.config import defaults
from ctdem.dem.scene import materials_from_config
from ctdem.errors import InputError

R_M = 0.5e-3


def _config():
    config = defaults()
    config["material"]["bond_tolerance"] = 1.0 + 1e-6  # touching spheres, round-off
    return config


@pytest.fixture(scope="module")
def lattice_result():
    config = _config()
    rect = lattice_rectangle(0.012, 0.048, R_M, materials_from_config(config["material"]))
    return config, rect, respond(rect, config, steps_to_peak=10000)


def _closed_form(config, thickness_m):
    m = config["material"]
    kn = m["matrix_E_GPa"] * 1e9 * R_M  # pair rule: E 2 r r / (r + r)
    ks = m["nu"] * kn
    elastic = triangular_elastic_constants(kn, ks, thickness_m)
    strengths = triangular_strengths(kn, ks, m["matrix_T_MPa"] * 1e6 * R_M ** 2,
                                     m["matrix_C_MPa"] * 1e6 * R_M ** 2,
                                     math.tan(math.radians(m["friction_deg"])), 2 * R_M,
                                     thickness_m)
    return elastic, strengths


def test_closed_form_of_a_central_force_network():
    c = triangular_elastic_constants(3.0, 0.0, 2.0)
    assert c["E_Pa"] == pytest.approx(2.0 / math.sqrt(3.0) * 3.0 / 2.0)
    assert c["nu"] == pytest.approx(1.0 / 3.0)


def test_closed_form_matches_the_lattice_energy():
    """The strain energy summed bond by bond equals the plane-elastic energy of (E, nu)."""
    kn, ks, L, d = 2.0, 0.7, 0.3, 1.5
    c = triangular_elastic_constants(kn, ks, L)
    lam = c["E_Pa"] * c["nu"] / (1 - c["nu"] ** 2)  # plane Lame constants from E, nu
    mu = c["E_Pa"] / (2 * (1 + c["nu"]))
    eps = np.array([[1.3e-3, -0.4e-3], [-0.4e-3, 0.6e-3]])
    w = 0.0
    for phi in np.radians([90.0, 30.0, -30.0]):
        n = np.array([math.cos(phi), math.sin(phi)])
        t = np.array([-n[1], n[0]])
        w += 0.5 * d ** 2 * (kn * (n @ eps @ n) ** 2 + ks * (n @ eps @ t) ** 2)
    w /= math.sqrt(3.0) / 2 * d ** 2 * L  # three bonds per sphere, area per sphere
    expected = 0.5 * lam * np.trace(eps) ** 2 + mu * np.sum(eps * eps)
    assert w == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("mode", ["tension", "compression"])
def test_virtual_test_recovers_E_and_nu(lattice_result, mode):
    config, rect, result = lattice_result
    elastic, _ = _closed_form(config, rect.scene.thickness_m)
    test = result["tests"][mode]
    assert test["E_Pa"] == pytest.approx(elastic["E_Pa"], rel=0.02)
    assert test["nu"] == pytest.approx(elastic["nu"], rel=0.02)
    lo, hi = test["window"]["strain_axial"]
    assert 0 < lo < hi < test["peak_strain"]


def test_tensile_strength_is_the_bond_capacity(lattice_result):
    config, rect, result = lattice_result
    _, strengths = _closed_form(config, rect.scene.thickness_m)
    assert strengths["tension_mode"] == "tension"
    assert result["tests"]["tension"]["peak_reached"]
    assert result["f_t_Pa"] == pytest.approx(strengths["f_t_Pa"], rel=0.03)


def test_radius_length_capacity_makes_f_t_independent_of_the_sphere_size():
    """Under T min(R) L the closed form's f_t is T / 2 (d = 2R apart, one bond each) at any R,
    and the virtual tension test of a lattice with L = 4 R meets it."""
    config = _config()
    config["material"]["bond_capacity"] = "radius_length"
    m = config["material"]
    L = 4 * R_M
    kn_per_r, ks_per_r = m["matrix_E_GPa"] * 1e9, m["nu"] * m["matrix_E_GPa"] * 1e9
    tanphi = math.tan(math.radians(m["friction_deg"]))
    T, C = m["matrix_T_MPa"] * 1e6, m["matrix_C_MPa"] * 1e6
    f_t = [triangular_strengths(kn_per_r * r, ks_per_r * r, T * r * L, C * r * L, tanphi,
                                2 * r, L)["f_t_Pa"] for r in (0.25e-3, 0.5e-3, 1e-3)]
    assert f_t == pytest.approx([f_t[0]] * 3, rel=1e-12)
    rect = lattice_rectangle(0.012, 0.048, R_M, materials_from_config(m), thickness_m=L)
    result = respond(rect, config, tests=("tension",), steps_to_peak=10000)
    assert result["tests"]["tension"]["peak_reached"]
    assert result["f_t_Pa"] == pytest.approx(f_t[1], rel=0.03)


def test_result_says_how_each_value_was_measured(lattice_result):
    _, _, result = lattice_result
    how = result["how"]
    assert set(how) == {"E_Pa", "nu", "f_t_Pa", "f_c_Pa"}
    assert how["E_Pa"]["test"] == how["nu"]["test"] == "compression"
    lo, hi = how["E_Pa"]["strain_window"]
    assert 0 < lo < hi < how["f_c_Pa"]["peak_strain"]
    assert how["f_t_Pa"]["peak_reached"] and how["f_c_Pa"]["peak_reached"]
    assert result["f_c_Pa"] > result["f_t_Pa"] > 0


def test_too_small_a_specimen_is_refused():
    config = _config()
    with pytest.raises(InputError, match="too small for a virtual test"):
        lattice_rectangle(0.005, 0.048, R_M, materials_from_config(config["material"]))
