"""The reference's distance from the quasi-static limit, fitted over the rate ladder
(``ctdem.dem.rate_limit``), on constructed per-seed errors with known answers."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from ctdem.dem.rate_limit import reference_rate_bias

ROOT = Path(__file__).resolve().parents[2]
RATES = np.array([0.025, 0.05, 0.1, 0.2, 0.4])  # m/s: the trade study's ladder
V_REF = 0.0125


def _ladder(b, p, spread, seeds_per_setting=20, disjoint=False):
    """Per-seed errors against the reference of sigma_0 (1 + b (v / v_ref)^p), each setting's
    seeds scattered by +-spread about the exact error, so that every mean is exact."""
    errors = []
    for k, v in enumerate(RATES):
        exact = (1 + b * (v / V_REF) ** p) / (1 + b) - 1
        first = k * seeds_per_setting if disjoint else 0
        errors.append({first + s: exact + (spread if s % 2 else -spread)
                       for s in range(seeds_per_setting)})
    return errors


@pytest.mark.parametrize("b, p", [(0.004, 1.5), (-0.002, 1.0), (0.001, 2.7)])
def test_exact_errors_give_back_the_reference_bias_and_the_exponent(b, p):
    fit = reference_rate_bias(RATES, _ladder(b, p, 0.05), V_REF, draws=200)
    # the grid of p is 0.001 wide: b follows p to that resolution
    assert fit["p"] == pytest.approx(p, abs=1e-3)
    assert fit["bias"] == pytest.approx(b, rel=5e-3, abs=1e-7)
    assert fit["chi2"] == pytest.approx(0.0, abs=1e-6)
    assert fit["dof"] == 3 and fit["points"] == 5 and fit["seeds"] == 20
    if p == 1.0:
        assert fit["linear_bias"] == pytest.approx(b, rel=1e-9)


def test_the_bootstrap_sd_of_the_line_matches_its_closed_form():
    # p = 1 and independent seeds per setting: the weighted least-squares c = b / (1 + b)
    # has sd 1 / sqrt(sum(z^2 / se^2)), z = x - 1, and b = c / (1 - c) has it times
    # 1 / (1 - c)^2; the seed bootstrap resamples each mean with the sd
    # se sqrt((n - 1) / n) (n seeds, the population sd).
    n, spread = 20, 0.05
    fit = reference_rate_bias(RATES, _ladder(0.003, 1.0, spread, n, disjoint=True), V_REF,
                              draws=4000)
    se = spread * math.sqrt(n / (n - 1)) / math.sqrt(n)
    z = RATES / V_REF - 1
    c = 0.003 / 1.003
    closed = math.sqrt((n - 1) / n) / math.sqrt(np.sum(z ** 2 / se ** 2)) / (1 - c) ** 2
    # 4000 draws: the sd is estimated to about 1.1 %; 5 % leaves room on any CPU
    assert fit["linear_se"] == pytest.approx(closed, rel=0.05)


def test_the_bootstrap_is_deterministic_for_its_seed():
    errors = _ladder(0.004, 1.5, 0.05)
    rng = np.random.default_rng(3)
    errors = [{s: e + 0.01 * rng.standard_normal() for s, e in d.items()} for d in errors]
    one = reference_rate_bias(RATES, errors, V_REF, draws=300)
    assert one == reference_rate_bias(RATES, errors, V_REF, draws=300)
    assert one["se"] > 0 and one["bias_p95"] >= abs(one["bias"]) * 0.5


def test_a_straight_line_through_curved_data_is_rejected_by_its_chi_square():
    # like the random discs' ladder: steep at the fast end. The power law fits; the line is
    # rejected at the 0.1 % level (18.47: chi-square of 4 degrees of freedom) and
    # extrapolates a larger bias
    errors = _ladder(0.0015, 1.6, 0.05)
    fit = reference_rate_bias(RATES, errors, V_REF, draws=100)
    assert fit["chi2"] == pytest.approx(0.0, abs=1e-6)
    assert fit["linear_chi2"] > 18.47
    assert fit["linear_bias"] > fit["bias"]


@pytest.mark.parametrize("rates, errors, message", [
    (RATES[:2], [{0: 0.1, 1: 0.2}] * 2, "at least three"),
    (np.r_[V_REF, RATES[1:]], [{0: 0.1, 1: 0.2}] * 5, "exceed the reference"),
    (RATES, [{0: 0.1}] * 5, "at least two seeds"),
])
def test_a_ladder_that_cannot_be_fitted_is_refused(rates, errors, message):
    with pytest.raises(ValueError, match=message):
        reference_rate_bias(rates, errors, V_REF, draws=10)


def test_the_trade_study_fits_its_ladder_per_kind_from_its_rows():
    sys.path.insert(0, str(ROOT / "benchmarks" / "trade"))
    import tradelib

    with open(ROOT / "benchmarks" / "trade" / "config.yaml") as fh:
        study = yaml.safe_load(fh)
    ladder = study["rate_ladder"]
    rates = [tradelib.setting_dem(study, s)["velocity_m_s"] for s in ladder]
    ref_rate = tradelib.setting_dem(study, study["reference"])["velocity_m_s"]
    assert ref_rate < min(rates)
    # every ladder setting changes the base's rate and nothing else
    for s in ladder:
        assert set(study["settings"][s]["dem"]) <= {"velocity_m_s"}
    rows = []
    for kind, b in (("ct", 0.002), ("random", 0.006)):
        for setting, per_seed in zip(ladder, _ladder(b, 1.5, 0.04)):
            rows += [{"setting": setting, "kind": kind, "seed": s, "err_sigma_max": e}
                     for s, e in per_seed.items()]
        rows.append({"setting": ladder[0], "kind": kind, "seed": 99,
                     "err_sigma_max": math.nan})  # a failed run is left out
    fit = tradelib.reference_bias(rows, study)
    assert fit["ct"]["bias"] == pytest.approx(0.002, rel=5e-3)
    assert fit["random"]["bias"] == pytest.approx(0.006, rel=5e-3)
    assert fit["ct"]["settings"] == ladder
