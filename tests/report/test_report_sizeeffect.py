"""The size-effect fit recovers known parameters and gives honest uncertainties."""

import math

import numpy as np
import pytest

from ctdem.errors import InputError
from ctdem.report.sizeeffect import (
    BOOTSTRAP_RESAMPLES,
    bazant,
    fit_replicates,
    fit_size_effect,
    size_effect_sentence,
)


def test_exact_data_give_the_parameters_back():
    D = np.array([50.0, 74.0, 100.0, 150.0, 290.0])
    fit = fit_size_effect(D, bazant(D, 4.0, 80.0, 1.5))
    assert fit.model == "bazant_residual"
    assert fit.params["sigma0"] == pytest.approx(4.0, rel=1e-6)
    assert fit.params["D0"] == pytest.approx(80.0, rel=1e-6)
    assert fit.params["sigma_r"] == pytest.approx(1.5, rel=1e-6)
    assert fit.rms < 1e-9


def test_three_diameters_take_the_plain_law():
    D = np.array([50.0, 100.0, 150.0])
    fit = fit_size_effect(D, bazant(D, 5.0, 60.0))
    assert fit.model == "bazant"
    assert fit.params["D0"] == pytest.approx(60.0, rel=1e-6)
    assert fit.params["sigma_r"] == 0.0 and math.isnan(fit.errors["sigma_r"])


def test_noisy_replicates_lie_within_three_standard_errors():
    rng = np.random.default_rng(0)
    D = np.repeat([50.0, 100.0, 200.0, 400.0], 5)
    sigma = bazant(D, 4.0, 100.0) + rng.normal(0.0, 0.03, D.size)
    fit = fit_size_effect(D, sigma, model="bazant")
    for name, true in (("sigma0", 4.0), ("D0", 100.0)):
        err = fit.errors[name]
        assert 0 < err < 0.3 * true
        assert abs(fit.params[name] - true) < 3 * err
    assert fit.rms == pytest.approx(0.03, rel=0.4)
    lower, upper = fit.band(np.array([50.0, 400.0]))
    assert np.all(upper > lower) and np.all(upper - lower < 0.2)


def test_two_diameters_are_exact_without_errors():
    fit = fit_size_effect([50.0, 150.0], [3.5, 3.0])
    assert fit(np.array([50.0, 150.0])) == pytest.approx([3.5, 3.0], rel=1e-6)
    assert math.isnan(fit.errors["D0"]) and fit.band(np.array([100.0])) is None


def test_one_diameter_is_an_input_error():
    with pytest.raises(InputError, match="distinct diameter"):
        fit_size_effect([50.0, 50.0], [3.5, 3.4])


def test_replicates_without_noise_give_the_parameters_back_exactly():
    D = np.repeat([25.0, 35.0, 45.0, 60.0], 3)
    fit = fit_replicates(D, bazant(D, 4.0, 40.0), model="bazant")
    assert fit.params["sigma0"] == pytest.approx(4.0, rel=1e-7)
    assert fit.params["D0"] == pytest.approx(40.0, rel=1e-6)
    assert fit.weighting.startswith("unweighted: no diameter has two different replicates")
    assert fit.fall == pytest.approx(100 * (1 - math.sqrt(1.625 / 2.5)), rel=1e-6)
    low, high = fit.intervals()["fall"]  # every resample is the data again
    assert low == pytest.approx(fit.fall, rel=1e-6) and high == pytest.approx(fit.fall, rel=1e-6)


def test_each_point_is_weighted_by_its_diameters_scatter_and_n1_by_the_pooled_one():
    rng = np.random.default_rng(2)
    D = np.array([25.0] * 4 + [35.0] * 4 + [45.0])
    sigma = bazant(D, 4.0, 40.0) + rng.normal(0.0, 1.0, D.size) * np.where(D == 25, 0.02, 0.1)
    fit = fit_replicates(D, sigma, model="bazant", resamples=200)
    sd25, sd35 = np.std(sigma[:4], ddof=1), np.std(sigma[4:8], ddof=1)
    pooled = math.sqrt((3 * sd25**2 + 3 * sd35**2) / 6)
    same = fit_size_effect(D, sigma, model="bazant",
                           sigma_weights=[sd25] * 4 + [sd35] * 4 + [pooled])
    assert fit.params["sigma0"] == pytest.approx(same.params["sigma0"], rel=1e-9)
    assert fit.params["D0"] == pytest.approx(same.params["D0"], rel=1e-9)
    assert "the pooled sd" in fit.weighting and "D = 45 mm" in fit.weighting
    unweighted = fit_size_effect(D, sigma, model="bazant")
    assert abs(fit.params["D0"] - unweighted.params["D0"]) > 1e-3  # the weights matter


def test_noisy_replicates_hold_the_truth_within_their_bootstrap_intervals():
    rng = np.random.default_rng(0)
    D = np.repeat([25.0, 35.0, 45.0, 70.0], 6)
    true = {"sigma0": 4.0, "D0": 40.0, "fall": 100 * (1 - math.sqrt(1.625 / 2.75))}
    fit = fit_replicates(D, bazant(D, 4.0, 40.0) + rng.normal(0.0, 0.04, D.size),
                         model="bazant")
    assert len(fit.boot) == BOOTSTRAP_RESAMPLES
    ci = fit.intervals()
    for name, value in true.items():
        low, high = ci[name]
        assert low < value < high, name
        assert low < (fit.fall if name == "fall" else fit.params[name]) < high
    assert ci["fall"][1] - ci["fall"][0] < 10.0  # 4 % scatter, 24 replicates: a few %
    lower, upper = fit.band(np.array([25.0, 70.0]))
    assert np.all(lower < fit(np.array([25.0, 70.0]))) and np.all(upper > lower)


def test_a_constant_strength_is_the_limit_D0_inf_and_falls_by_zero():
    D = np.repeat([25.0, 35.0, 45.0], 2)
    sigma = np.array([2.0, 2.2, 2.1, 2.1, 2.2, 2.0])  # means equal: no size effect
    fit = fit_replicates(D, sigma, model="bazant")
    assert fit.params["D0"] == math.inf and fit.params["sigma0"] == pytest.approx(2.1)
    assert fit.fall == 0.0 and fit.intervals()["fall"][0] == 0.0


def _replicates(fall_percent, noise, seed):
    """Five replicates at 25, 35 and 45 mm of a law falling by ``fall_percent`` % (D0 from
    it) with a relative normal scatter ``noise``."""
    rng = np.random.default_rng(seed)
    D = np.repeat([25.0, 35.0, 45.0], 5)
    r = (1 - fall_percent / 100) ** 2  # (1 + 25/D0) / (1 + 45/D0)
    D0 = (45 * r - 25) / (1 - r)
    return D, bazant(D, 3.0, D0) * (1 + rng.normal(0.0, noise, D.size))


def test_the_sentence_for_a_clear_size_effect():
    D, sigma = _replicates(15.0, 0.01, seed=4)
    fit = fit_replicates(D, sigma, model="bazant")
    low, high = fit.intervals()["fall"]
    assert 10 < low < 15 < high < 20
    assert size_effect_sentence(fit) == (
        f"sigma_max falls by {fit.fall:.1f} % (95 % CI {low:.1f} to {high:.1f} %) "
        "from D = 25 to D = 45 mm.")


def test_the_sentence_when_the_data_do_not_resolve_it():
    D, sigma = _replicates(3.0, 0.08, seed=5)  # a 3 % effect under 8 % scatter
    fit = fit_replicates(D, sigma, model="bazant")
    assert fit.intervals()["fall"][0] == 0.0
    text = size_effect_sentence(fit)
    assert text.startswith("The data do not resolve a size effect: the fitted sigma_max falls by")
    assert "contains 0" in text
    single = fit_replicates([25.0, 35.0, 45.0], [3.0, 2.8, 2.6], model="bazant")
    assert single.boot is None
    assert "without a confidence interval (no bootstrap: one replicate per diameter)" in \
        size_effect_sentence(single)
    assert size_effect_sentence(None, "1 diameter") == (
        "The data do not resolve a size effect: no size-effect fit (1 diameter).")
