"""The size-effect fit recovers known parameters and gives honest uncertainties."""

import math

import numpy as np
import pytest

from ctdem.errors import InputError
from ctdem.report.sizeeffect import bazant, fit_size_effect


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
