"""Each metric of ctdem.analysis on a constructed input with a known answer."""

import math

import numpy as np
import pytest

from ctdem.analysis import contacts, energy, fpz, strength


def test_nominal_stress_is_2P_over_piDL():
    sigma = strength.nominal_stress([0.0, 500.0], 0.1, 0.002)
    assert sigma[1] == pytest.approx(2 * 500.0 / (math.pi * 0.1 * 0.002))
    assert sigma[0] == 0.0


def _softening_curve(D, sigma_max, slope_mpa_per_permille, n=200):
    """sigma rises linearly in CMOD to the peak, then falls along a line of known slope."""
    c_pk = 1e-5
    c = np.linspace(0, 4e-5, n)
    x_pm = c / D * 1000
    x_pk = c_pk / D * 1000
    s = np.where(c <= c_pk, sigma_max * c / c_pk,
                 np.maximum(sigma_max + slope_mpa_per_permille * (x_pm - x_pk), 0.1 * sigma_max))
    return s * 1e6, c


@pytest.mark.parametrize("slope", [-2.0, -10.0, -40.0])
def test_alpha_of_a_softening_line_of_known_slope(slope):
    D = 0.05
    sigma, cmod = _softening_curve(D, 3.5, slope)
    res = strength.softening_angle(sigma, cmod, D)
    assert res["method"] == "fit"
    assert res["alpha_deg"] == pytest.approx(math.degrees(math.atan(-slope)), abs=1e-6)
    assert res["slope"] == pytest.approx(slope, rel=1e-6)


def test_alpha_depends_on_the_cmod_unit_as_documented():
    D = 0.05
    sigma, cmod = _softening_curve(D, 3.5, -10.0)
    res = strength.softening_angle(sigma, cmod, D, unit="percent")
    # 1 % = 10 permille: the slope per percent is ten times the slope per permille.
    assert res["alpha_deg"] == pytest.approx(math.degrees(math.atan(100.0)), abs=1e-6)


def test_alpha_chord_for_a_sudden_drop_and_beyond_vertical():
    D = 0.1
    sigma = np.array([0, 1, 2, 3, 0.5, 0.4]) * 1e6
    cmod = np.array([0, 1, 2, 3, 3, 4]) * 1e-6
    res = strength.softening_angle(sigma, cmod, D)
    assert res["method"] == "chord" and res["alpha_deg"] == pytest.approx(90.0)
    cmod_back = np.array([0, 1, 2, 3, 2.9, 4]) * 1e-6
    res = strength.softening_angle(sigma, cmod_back, D)
    expected = math.degrees(math.atan2(2.5, -0.1e-6 / D * 1000))
    assert res["alpha_deg"] == pytest.approx(expected) and res["alpha_deg"] > 90


def test_alpha_beyond_vertical_when_cmod_closes_along_the_fit():
    # After the peak sigma falls from 3 to 1 MPa while CMOD/D goes back by 0.1 permille.
    D = 0.05
    sigma = np.r_[np.linspace(0, 3, 20), np.linspace(3, 1, 21)[1:]] * 1e6
    x_pm = np.r_[np.linspace(0, 0.5, 20), 0.5 - np.linspace(0, 0.1, 21)[1:]]
    res = strength.softening_angle(sigma, x_pm * D / 1000, D)
    assert res["method"] == "fit"
    assert res["alpha_deg"] == pytest.approx(180 - math.degrees(math.atan(2 / 0.1)), abs=1e-6)


def test_alpha_nan_without_softening():
    sigma = np.linspace(0, 3e6, 50)
    assert math.isnan(strength.softening_angle(sigma, np.linspace(0, 1e-5, 50), 0.05)["alpha_deg"])


def test_peak_and_snap_back_recognised():
    # Known peak at index 40; after it v falls back by 0.02 mm while CMOD grows.
    cmod = np.linspace(0, 3e-5, 100)
    v = np.concatenate([np.linspace(0, 0.2e-3, 41), 0.2e-3 - np.linspace(0, 0.02e-3, 30)[1:],
                        0.18e-3 + np.linspace(0, 0.05e-3, 31)[1:]])
    P = np.concatenate([np.linspace(0, 500, 41), np.linspace(500, 100, 60)[1:]])
    ipk = strength.peak_index(P)
    assert ipk == 40
    res = strength.snap_back(v[ipk:], cmod[ipk:])
    assert res["snap_back"] and res["snap_back_dv_m"] == pytest.approx(0.02e-3)
    # Velocity control: v never decreases, no snap-back.
    monotone = strength.snap_back(np.linspace(0, 1e-3, 60), np.linspace(0, 1e-4, 60))
    assert not monotone["snap_back"] and monotone["snap_back_dv_m"] == 0.0
    # A fall-back below the tolerance does not count.
    small = strength.snap_back([0, 1.0, 0.999, 1.2], [0, 1, 2, 3], tolerance=0.005)
    assert not small["snap_back"]


def _strip_particles(rng, D, n=3000):
    x = rng.uniform(-D / 2, D / 2, n)
    y = rng.uniform(-0.01, 0.01, n)
    keep = np.hypot(x, y) < D / 2
    return x[keep], y[keep]


@pytest.mark.parametrize("width_mm,centre_mm", [(3.9, 0.0), (2.0, 4.0), (6.0, -3.0)])
def test_fpz_width_of_a_jump_of_known_width(width_mm, centre_mm):
    rng = np.random.default_rng(1)
    D = 0.05
    x, y = _strip_particles(rng, D)
    J = 5e-6
    ux = 2e-4 * x + 1e-5 * y + J * fpz.ramp_basis(x, centre_mm / 1e3, width_mm / 1e3)
    ux += rng.normal(0, 0.03 * J, x.size)
    res = fpz.fpz_from_jump(x, y, ux, D, strip_m=0.01, bin_m=5e-4)
    assert res["width_m"] * 1e3 == pytest.approx(width_mm, abs=0.25)
    assert res["centre_m"] * 1e3 == pytest.approx(centre_mm, abs=0.2)
    assert res["jump_m"] == pytest.approx(J, rel=0.05)


def test_fpz_width_holds_with_loose_particles_and_turning_halves():
    """A split disc's halves turn apart (the jump grows with y) and a few fragments fly off:
    the width is the one built in, and the fragments are counted as loose."""
    rng = np.random.default_rng(4)
    D = 0.05
    x, y = _strip_particles(rng, D)
    J, K = 5e-6, 2e-3                       # jump at mid-height (m), its gradient in y (-)
    ux = 2e-4 * x + (J + K * y) * fpz.ramp_basis(x, 0.002, 0.003)
    ux += rng.normal(0, 0.03 * J, x.size)
    inside = np.flatnonzero((np.abs(y) < 0.005) & (np.abs(x) < 0.02))
    flying = rng.choice(inside, 6, replace=False)
    ux[flying] += rng.choice([-1.0, 1.0], 6) * 40 * J
    res = fpz.fpz_from_jump(x, y, ux, D, strip_m=0.01, bin_m=5e-4)
    assert res["width_m"] * 1e3 == pytest.approx(3.0, abs=0.25)
    assert res["jump_m"] == pytest.approx(J, rel=0.05)
    assert res["loose"] == 6


def test_a_zone_wider_than_a_quarter_of_d_is_found_and_a_smooth_field_is_not():
    """Grains of a fifth of D make zones of a quarter of D and more; a ramp the search would
    take past its bound (a third of D) is a smooth field, NaN however well it explains."""
    rng = np.random.default_rng(5)
    D = 0.03
    x, y = _strip_particles(rng, D)
    J = 2e-5
    wide = 0.28 * D
    assert 0.25 * D < wide < fpz.WIDTH_BOUND_OVER_D * D
    ux = 2e-4 * x + J * fpz.ramp_basis(x, 0.0, wide) + rng.normal(0, 0.03 * J, x.size)
    res = fpz.fpz_from_jump(x, y, ux, D, strip_m=0.01, bin_m=5e-4)
    assert res["width_m"] == pytest.approx(wide, abs=2.5e-4)
    smooth = 2e-4 * x + J * np.sin(np.pi * x / D) + rng.normal(0, 0.03 * J, x.size)
    res = fpz.fpz_from_jump(x, y, smooth, D, strip_m=0.01, bin_m=5e-4)
    assert res["located"] and math.isnan(res["width_m"])


def test_an_inclined_crack_widens_a_vertical_ramp_and_its_own_slope_recovers_the_width():
    """A sharp zone 1.5 mm wide crossing the 10 mm strip at 25 degrees: a vertical ramp sees
    it spread over about the 4.7 mm it travels across the strip; the ramp along the crack's
    own slope (dx/dy) finds the width and the centre at mid-height built in."""
    rng = np.random.default_rng(6)
    D, J, w, xc = 0.04, 2e-5, 0.0015, 0.001
    slope = math.tan(math.radians(25.0))
    x, y = _strip_particles(rng, D)
    ux = 2e-4 * x + J * fpz.ramp_basis(x - slope * y, xc, w) + rng.normal(0, 0.03 * J, x.size)
    vertical = fpz.fpz_from_jump(x, y, ux, D, strip_m=0.01, bin_m=5e-4)
    inclined = fpz.fpz_from_jump(x, y, ux, D, strip_m=0.01, bin_m=5e-4, slope=slope)
    assert vertical["width_m"] > 2.5 * w
    assert inclined["width_m"] == pytest.approx(w, abs=2.5e-4)
    assert inclined["centre_m"] == pytest.approx(xc, abs=2e-4)
    assert inclined["explained"] > vertical["explained"] + 0.05
    uy = -1e-3 * y + 4e-6 * fpz.ramp_basis(x - slope * y, xc, w)
    moved = fpz.crack_displacements(x, y, ux, uy, centre_m=xc, width_m=w, strip_m=0.01,
                                    slope=slope)
    assert moved["tangential_m"] == pytest.approx(4e-6, rel=1e-6)


@pytest.mark.parametrize("theta_deg", [0.0, 20.0, -32.5])
def test_crack_slope_is_the_median_line_of_the_broken_bonds(theta_deg):
    """Bonds broken along x = 2 mm + tan(theta) y, scattered by a grain's size, with a
    quarter of them elsewhere (other cracks, the band's edge): the slope is the crack's."""
    rng = np.random.default_rng(7)
    y = rng.uniform(-0.005, 0.005, 120)
    x = 0.002 + math.tan(math.radians(theta_deg)) * y + rng.normal(0, 2e-4, y.size)
    stray = rng.random(y.size) < 0.25
    x[stray] = rng.uniform(-0.008, 0.012, stray.sum())
    far = np.r_[x, rng.uniform(0.02, 0.03, 40)]          # beyond the band: not counted
    slope = fpz.crack_slope(far, np.r_[y, rng.uniform(-0.005, 0.005, 40)], strip_m=0.01,
                            centre_m=0.002, half_band_m=0.01)
    assert math.degrees(math.atan(slope)) == pytest.approx(theta_deg, abs=2.0)
    assert fpz.crack_slope(x[:4], y[:4], strip_m=0.01, centre_m=0.002,
                           half_band_m=0.01) is None


def test_fpz_is_nan_without_a_jump():
    rng = np.random.default_rng(2)
    D = 0.05
    x, y = _strip_particles(rng, D)
    ux = 2e-4 * x + rng.normal(0, 1e-7, x.size)
    res = fpz.fpz_from_jump(x, y, ux, D, strip_m=0.01, bin_m=5e-4)
    assert math.isnan(res["width_m"]) and res["explained"] < 0.5


def test_crack_displacements_are_the_jumps_of_ux_and_uy():
    rng = np.random.default_rng(3)
    x, y = _strip_particles(rng, 0.05)
    ramp = fpz.ramp_basis(x, 0.001, 0.004)
    ux = 3e-4 * x + 7e-6 * ramp
    uy = -1e-3 * y + 1e-6 * ramp
    res = fpz.crack_displacements(x, y, ux, uy, centre_m=0.001, width_m=0.004, strip_m=0.01)
    assert res["normal_m"] == pytest.approx(7e-6, rel=1e-9)
    assert res["tangential_m"] == pytest.approx(1e-6, rel=1e-9)


def test_broken_bond_band_of_known_width():
    rng = np.random.default_rng(4)
    mx = rng.uniform(-0.002, 0.002, 400)
    my = rng.uniform(-0.02, 0.02, 400)
    res = fpz.broken_bond_band(mx, my, strip_m=0.01)
    assert res["width_m"] == pytest.approx(0.004, rel=0.08)
    assert 60 < res["bonds"] < 140
    assert math.isnan(fpz.broken_bond_band(mx[:3], my[:3], strip_m=0.01)["width_m"])


def _ledger(rng, k=50):
    terms = {t: np.cumsum(rng.uniform(0, 1, k)) for t in energy.INTERNAL_TERMS}
    internal = sum(terms.values())
    terms["residual"] = 0.01 * internal
    terms["W"] = internal + terms["residual"]
    return terms


def test_energy_split_sums_to_its_total_and_shares_to_one():
    rng = np.random.default_rng(5)
    whole = _ledger(rng)
    f = {t: rng.uniform(0.1, 0.9) for t in energy.INTERNAL_TERMS}
    band = {t: f[t] * whole[t] for t in energy.INTERNAL_TERMS}
    rest = {t: (1 - f[t]) * whole[t] for t in energy.INTERNAL_TERMS}
    assert energy.split_mismatch(whole, band, rest) < 1e-12
    bad = dict(rest, damping=rest["damping"] * 1.5)
    assert energy.split_mismatch(whole, bad, rest) > 1e-3
    ar = energy.absorbed_released(band, rest, 20)
    assert ar["absorbed_J"] + ar["released_J"] == pytest.approx(
        energy.internal_total(whole)[20], rel=1e-12)
    expected_ratio = sum(band[t][20] for t in band) / sum(rest[t][20] for t in rest)
    assert ar["ratio"] == pytest.approx(expected_ratio)
    shares = energy.shares_at(whole, 30)
    parts = sum(shares[t] for t in (*energy.INTERNAL_TERMS, "residual"))
    assert parts == pytest.approx(1.0, abs=1e-12)
    assert shares["elastic"] == pytest.approx(shares["elastic_normal"] + shares["elastic_shear"])
    stats = energy.residual_stats(whole, 30)
    assert stats["peak"] == pytest.approx(0.01 / 1.01)
    assert stats["max"] == pytest.approx(0.01 / 1.01)


def test_broken_counts_by_kind_mode_and_time():
    kind = np.array([0, 0, 1, 1, 0, 1, 0])
    step = np.array([10, 50, 20, 80, -1, 100, 30])
    mode = np.array([1, 2, 1, 1, 0, 2, 1])
    c = contacts.broken_counts(kind, step, mode, step_peak=30)
    assert c["matrix_tension_peak"] == 2 and c["itz_tension_peak"] == 1
    assert c["matrix_shear_peak"] == 0 and c["total_peak"] == 3
    assert c["matrix_shear_end"] == 1 and c["itz_shear_end"] == 1 and c["itz_tension_end"] == 2
    assert c["total_end"] == 6 and c["total_after"] == 3 and c["itz_tension_after"] == 1


def test_strong_force_shares_and_maxima_leave_out_the_loaders():
    phase = np.array([1, 1, 1, 1, 1, 3])
    i = np.array([0, 0, 1, 2, 3, 5, 1])
    j = np.array([1, 2, 3, 4, 4, 0, 2])
    fn = np.array([10.0, 6.0, 4.0, -2.0, -0.5, 1000.0, -0.9])
    res = contacts.strong_forces(fn, i, j, phase, fraction=0.5)
    assert res["max_compressive_N"] == 10.0 and res["max_tensile_N"] == 2.0
    assert res["strong_compressive_share"] == pytest.approx(2 / 3)
    assert res["strong_tensile_share"] == pytest.approx(1 / 3)
    assert res["contacts"] == 6
    # Means: compressive 20/3, tensile 3.4/3 -> above the mean: 1 of 3 and 1 of 3.
    assert res["above_mean_compressive_share"] == pytest.approx(1 / 3)
    assert res["above_mean_tensile_share"] == pytest.approx(1 / 3)
    assert res["mean_tensile_N"] == pytest.approx(3.4 / 3)
    assert res["max_compressive_with_loaders_N"] == 1000.0  # the loader's contact counted


def test_the_largest_force_with_the_loaders_is_the_specimens_when_the_loader_bears_less():
    phase = np.array([1, 1, 3])
    res = contacts.strong_forces(np.array([8.0, 3.0, -1.0]), np.array([0, 2, 0]),
                                 np.array([1, 0, 1]), phase)
    assert res["max_compressive_with_loaders_N"] == res["max_compressive_N"] == 8.0
    none = contacts.strong_forces(np.array([-1.0]), np.array([0]), np.array([1]), phase)
    assert none["max_compressive_with_loaders_N"] == 0.0 and none["max_compressive_N"] == 0.0


def test_the_force_chains_are_the_strong_compressive_contacts_the_shares_count():
    phase = np.array([1, 1, 1, 1, 1, 3])
    i = np.array([0, 0, 1, 2, 3, 5, 1])
    j = np.array([1, 2, 3, 4, 4, 0, 2])
    fn = np.array([10.0, 6.0, 4.0, -2.0, -0.5, 1000.0, -0.9])
    strong, threshold = contacts.strong_compressive(fn, i, j, phase, fraction=0.5)
    assert threshold == 5.0  # half the largest specimen contact, the loader's 1000 N left out
    assert strong.tolist() == [True, True, False, False, False, False, False]
    share = contacts.strong_forces(fn, i, j, phase, fraction=0.5)["strong_compressive_share"]
    assert strong.sum() / 3 == pytest.approx(share)
    none, no_threshold = contacts.strong_compressive(-np.abs(fn), i, j, phase)
    assert not none.any() and np.isnan(no_threshold)
