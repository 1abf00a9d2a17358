"""benchmarks/disc_compliance.py: the elastic disc's shortening along its loaded diameter."""

import math
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))

import disc_compliance  # noqa: E402


@pytest.mark.parametrize("rho", [0.25, 0.5, 0.9])
@pytest.mark.parametrize("nu", [0.2, 0.35])
def test_a_narrow_load_gives_the_point_load_shortening(rho, nu):
    # Two opposed point loads: s_y / sigma_s = 1 - 4 / (1 - rho^2), s_x / sigma_s = 1 along the
    # axis, so the shortening between +-rho R over D is 4 artanh(rho) - (1 - nu) rho.  An arc of
    # b / D = 1e-4 differs from it by O((b / D)^2 / (1 - rho)^2) inside the disc.
    exact = 4.0 * math.atanh(rho) - (1.0 - nu) * rho
    assert disc_compliance.axis_shortening_factor(rho, 1e-4, nu) == pytest.approx(exact, rel=1e-6)


@pytest.mark.parametrize("nu", [0.0, 0.2, 0.4])
def test_a_load_over_the_whole_rim_gives_the_uniform_pressure_shortening(nu):
    # Arcs of half-angle pi/2 are a uniform pressure p = pi sigma_s / 2 all round: s_x = s_y =
    # -p, so the diameter shortens by p (1 - nu) / E over D.
    half_angle = 0.5 * math.pi - 1e-6
    got = disc_compliance.axis_shortening_factor(1.0, math.sin(half_angle), nu)
    assert got == pytest.approx(0.5 * math.pi * (1.0 - nu), rel=1e-5)


def test_the_shortening_grows_as_the_load_narrows():
    widths = [0.5, 0.25, 0.1, 0.05, 0.02]
    g = [disc_compliance.axis_shortening_factor(1.0, b, 0.2) for b in widths]
    assert all(a < b for a, b in zip(g, g[1:]))
