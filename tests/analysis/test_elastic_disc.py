"""The arc-loaded elastic disc against Hondros's closed form and its own boundary conditions."""

import math

import numpy as np
import pytest

from ctdem.analysis.elastic_disc import (
    arc_load_stresses,
    axis_shortening,
    band_energy_split,
    hondros_axis_stresses,
)

SMALL = {"terms": 400, "angles": 1024, "radii": 300}


@pytest.mark.parametrize("width_over_d", [0.02, 0.1, 0.25])
def test_series_matches_hondros_along_the_loaded_diameter(width_over_d):
    alpha = math.asin(width_over_d)
    rho = np.array([0.0, 0.2, 0.5, 0.7])
    _, s_rr, s_tt, _ = arc_load_stresses(rho, alpha, pressure=2.0e6)
    sigma_x, sigma_y = hondros_axis_stresses(rho, alpha, pressure=2.0e6)
    # theta = 0 is the loaded axis: the hoop stress there is sigma_x, the radial sigma_y
    np.testing.assert_allclose(s_tt[:, 0], sigma_x, rtol=1e-9, atol=1e-3)
    np.testing.assert_allclose(s_rr[:, 0], sigma_y, rtol=1e-9, atol=1e-3)


def test_narrow_load_gives_the_splitting_stress_at_the_centre():
    # P = p b per unit thickness; the centre's tension tends to 2 P / (pi D) as b -> 0
    width_over_d, pressure = 0.005, 1.0
    sigma_x, _ = hondros_axis_stresses(np.array([0.0]), math.asin(width_over_d), pressure)
    splitting = 2.0 * pressure * width_over_d / math.pi
    assert sigma_x[0] == pytest.approx(splitting, rel=1e-4)


def test_rim_carries_the_pressure_on_the_arcs_and_nothing_else():
    alpha = math.asin(0.25)
    theta, s_rr, _, s_rt = arc_load_stresses(np.array([1.0]), alpha, pressure=1.0,
                                             terms=2000, angles=8192)
    mid_arc = np.argmin(np.abs(theta - 0.0))
    free = np.argmin(np.abs(theta - 0.5 * math.pi))
    # the truncated series of a step converges on the rim like 1 / (terms x the distance to
    # the arc's end): a few 1e-3 of p at 0.25 rad from it
    assert s_rr[0, mid_arc] == pytest.approx(-1.0, abs=5e-3)
    assert s_rr[0, free] == pytest.approx(0.0, abs=5e-3)
    assert np.abs(s_rt).max() < 1e-9


def test_band_area_share_is_the_strip_of_the_circle():
    for width in (0.08, 0.3):
        split = band_energy_split(0.1, width, **SMALL)
        exact = 2.0 / math.pi * (width * math.sqrt(1.0 - width ** 2) + math.asin(width))
        assert split["band_area_share"] == pytest.approx(exact, rel=5e-3)


def test_a_band_over_the_whole_disc_holds_all_the_energy():
    assert band_energy_split(0.1, 1.0, **SMALL)["band_share"] == pytest.approx(1.0)


def test_band_share_falls_as_the_load_spreads():
    ratios = [band_energy_split(b, 0.08, **SMALL)["ratio"] for b in (0.01, 0.05, 0.1, 0.25)]
    assert all(a > b for a, b in zip(ratios, ratios[1:]))
    # the contact zones dominate a narrow load: the 4 mm band of a 50 mm disc, 10 % of its
    # area, holds most of the energy under b = D/100 and little under b = D/4
    assert ratios[0] > 2.0 and ratios[-1] < 0.5


def test_split_converges_with_the_series():
    coarse = band_energy_split(0.05, 0.08, **SMALL)["ratio"]
    fine = band_energy_split(0.05, 0.08, terms=1000, angles=4096, radii=800)["ratio"]
    assert coarse == pytest.approx(fine, rel=2e-3)


def test_methods_page_states_the_closed_form():
    from ctdem.report.pdf import METHODS

    text = " ".join(METHODS.split())
    values = [band_energy_split(b / d, 4.0 / d)["ratio"]
              for b, d in ((2.5, 50.0), (2.5, 150.0), (12.5, 50.0), (37.5, 150.0))]
    expected = (f"holds {values[0]:.2f} (D = 50 mm) and {values[1]:.2f} (150 mm) of the rest's "
                f"energy at b = 2.5 mm, {values[2]:.2f} and {values[3]:.2f} at b = D/4")
    assert expected in text


@pytest.mark.parametrize("rho", [0.25, 0.5, 0.9])
@pytest.mark.parametrize("nu", [0.2, 0.35])
def test_a_narrow_load_shortens_the_diameter_as_two_point_loads(rho, nu):
    # Two opposed point loads: s_y / sigma_s = 1 - 4 / (1 - rho^2), s_x / sigma_s = 1 along the
    # axis, so the shortening between +-rho R over D is 4 artanh(rho) - (1 - nu) rho.  An arc of
    # b / D = 1e-4 differs from it by O((b / D)^2 / (1 - rho)^2) inside the disc.
    exact = 4.0 * math.atanh(rho) - (1.0 - nu) * rho
    assert axis_shortening(rho, 1e-4, nu) == pytest.approx(exact, rel=1e-6)


@pytest.mark.parametrize("nu", [0.0, 0.2, 0.4])
def test_a_load_over_the_whole_rim_shortens_the_diameter_as_a_uniform_pressure(nu):
    # Arcs of half-angle pi/2 are a uniform pressure p = pi sigma_s / 2 all round: s_x = s_y =
    # -p, so the diameter shortens by p (1 - nu) / E over D.
    got = axis_shortening(1.0, math.sin(0.5 * math.pi - 1e-6), nu)
    assert got == pytest.approx(0.5 * math.pi * (1.0 - nu), rel=1e-5)


def test_the_shortening_adds_up_over_adjacent_stretches_and_grows_as_the_load_narrows():
    whole = axis_shortening(0.8, 0.1, 0.2, rho_low=-0.3)
    parts = axis_shortening(0.2, 0.1, 0.2, rho_low=-0.3) + axis_shortening(0.8, 0.1, 0.2,
                                                                            rho_low=0.2)
    assert parts == pytest.approx(whole, rel=1e-12)
    g = [axis_shortening(1.0, b, 0.2) for b in (0.5, 0.25, 0.1, 0.05, 0.02)]
    assert all(a < b for a, b in zip(g, g[1:]))
