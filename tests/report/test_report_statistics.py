"""Replicate statistics against hand values, scipy's t interval and the bootstrap's closed form."""

import math

import numpy as np
import pytest
from scipy import stats

from ctdem.report.statistics import (
    bootstrap_groups,
    group_by,
    percentile_interval,
    pooled_sd,
    summarize,
)


def test_mean_sd_se_and_t_interval_by_hand_and_by_scipy():
    s = summarize([1.0, 2.0, 3.0, 4.0, 5.0, math.nan])
    assert s.n == 5 and s.mean == 3.0
    assert s.sd == pytest.approx(math.sqrt(2.5), rel=1e-12)  # sum of squares 10 over n - 1
    assert s.se == pytest.approx(math.sqrt(2.5 / 5), rel=1e-12)
    half = 2.7764451051977987 * math.sqrt(0.5)  # t_{0.975, 4} from tables
    assert (s.ci_low, s.ci_high) == pytest.approx((3.0 - half, 3.0 + half), rel=1e-12)
    low, high = stats.t.interval(0.95, 4, loc=3.0, scale=math.sqrt(0.5))
    assert (s.ci_low, s.ci_high) == pytest.approx((low, high), rel=1e-12)


def test_two_values_take_the_wide_t_interval():
    s = summarize([2.0, 4.0])
    half = 12.706204736174698 * 1.0  # t_{0.975, 1}; se = sd / sqrt(2) = 1
    assert (s.sd, s.se) == pytest.approx((math.sqrt(2.0), 1.0), rel=1e-12)
    assert (s.ci_low, s.ci_high) == pytest.approx((3.0 - half, 3.0 + half), rel=1e-12)


def test_one_value_gives_the_mean_only_and_none_gives_nothing():
    s = summarize([4.2, math.nan])
    assert s.n == 1 and s.mean == 4.2
    assert all(math.isnan(v) for v in (s.sd, s.se, s.ci_low, s.ci_high))
    empty = summarize([math.nan])
    assert empty.n == 0 and math.isnan(empty.mean)


def test_group_by_and_pooled_sd():
    groups = group_by([50, 25, 50, 25, 25, 75], [1.0, 2.0, 3.0, 4.0, 6.0, 9.0])
    assert list(groups) == [25.0, 50.0, 75.0]
    assert list(groups[25.0]) == [2.0, 4.0, 6.0]
    # (2 - 1) * 2 + (3 - 1) * 4 over (2 - 1) + (3 - 1); the group of one adds nothing
    assert pooled_sd(groups.values()) == pytest.approx(math.sqrt(10.0 / 3.0), rel=1e-12)
    assert math.isnan(pooled_sd([np.array([1.0]), np.array([2.0])]))


def test_bootstrap_of_a_normal_mean_approaches_the_normal_interval():
    """For the mean of n normal values the bootstrap distribution is normal with sd
    sd_plugin / sqrt(n) (sd_plugin with 1/n), so the percentile interval tends to
    mean +- 1.96 sd_plugin / sqrt(n).  The Monte-Carlo error of a 2.5 % quantile from B
    resamples is sqrt(0.025 * 0.975 / B) / phi(1.96) = 0.06 se for B = 2000; the tolerance,
    0.25 se, is four of those (the normal sample's skewness is zero, n = 400 is large)."""
    rng = np.random.default_rng(7)
    x = rng.normal(10.0, 2.0, 400)
    means = bootstrap_groups([x], lambda sample: sample[0].mean(), 2000, seed=11)
    assert means.shape == (2000,)
    low, high = percentile_interval(means)
    se = x.std(ddof=0) / math.sqrt(x.size)
    z = stats.norm.ppf(0.975)
    assert low == pytest.approx(x.mean() - z * se, abs=0.25 * se)
    assert high == pytest.approx(x.mean() + z * se, abs=0.25 * se)
    again = bootstrap_groups([x], lambda sample: sample[0].mean(), 2000, seed=11)
    assert np.array_equal(means, again)  # the seed makes it reproducible


def test_bootstrap_resamples_within_each_group_and_drops_what_fails():
    groups = [np.array([1.0, 2.0]), np.array([10.0])]

    def statistic(sample):
        assert sample[0].size == 2 and list(sample[1]) == [10.0]  # sizes kept, n = 1 fixed
        if sample[0][0] == sample[0][1]:
            raise ValueError("degenerate")
        return sample[0].sum() + sample[1][0]

    values = bootstrap_groups(groups, statistic, 400, seed=3)
    assert set(values) == {13.0}  # the mixed resamples only
    assert 120 < values.size < 280  # half of 400 are mixed: binomial sd 10
    assert all(math.isnan(v) for v in percentile_interval(np.array([])))
