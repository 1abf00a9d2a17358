"""Statistics of replicate specimens: per-group mean, scatter and confidence interval, the
pooled scatter of several groups, and the percentile bootstrap over replicates.

A group is the set of replicates of one diameter.  The confidence interval of a group's
mean is Student's t interval with ``n - 1`` degrees of freedom,
``mean +- t_{(1+c)/2, n-1} sd / sqrt(n)``; with one value there is no scatter and every
statistic but the mean is NaN.  The bootstrap resamples the replicates within each group
with replacement (the group sizes kept), recomputes a statistic and takes the percentile
interval of its values (B. Efron, R. Tibshirani, "An Introduction to the Bootstrap",
Chapman & Hall 1993, ch. 13).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from scipy import stats

__all__ = ["CONFIDENCE", "Summary", "summarize", "group_by", "pooled_sd", "bootstrap_groups",
           "percentile_interval"]

#: Level of every confidence interval of the report (the usual 95 %).
CONFIDENCE = 0.95


@dataclasses.dataclass(frozen=True)
class Summary:
    """Mean, scatter and confidence interval of the finite values of one group.

    Attributes
    ----------
    n : int
        Number of finite values.
    mean : float
        Their mean (NaN when ``n = 0``).
    sd : float
        Sample standard deviation (``n - 1`` in the denominator); NaN below two values.
    se : float
        Standard error of the mean, ``sd / sqrt(n)``.
    ci_low, ci_high : float
        Student t confidence interval of the mean at :data:`CONFIDENCE`.
    """

    n: int
    mean: float
    sd: float
    se: float
    ci_low: float
    ci_high: float


def summarize(values, confidence=CONFIDENCE) -> Summary:
    """:class:`Summary` of ``values``, NaN values skipped.

    Examples
    --------
    >>> s = summarize([1.0, 2.0, 3.0, float("nan")])
    >>> s.n, s.mean, s.sd
    (3, 2.0, 1.0)
    >>> summarize([4.0]).sd
    nan
    """
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    n = int(x.size)
    if n == 0:
        return Summary(0, math.nan, math.nan, math.nan, math.nan, math.nan)
    mean = float(x.mean())
    if n == 1:
        return Summary(1, mean, math.nan, math.nan, math.nan, math.nan)
    sd = float(x.std(ddof=1))
    se = sd / math.sqrt(n)
    half = float(stats.t.ppf(0.5 * (1.0 + confidence), n - 1)) * se
    return Summary(n, mean, sd, se, mean - half, mean + half)


def group_by(keys, values) -> dict:
    """``values`` split by ``keys``: a dict from each distinct key (sorted) to the array of
    its values, in their order."""
    keys = np.asarray(keys, dtype=float)
    values = np.asarray(values, dtype=float)
    return {float(k): values[keys == k] for k in np.unique(keys)}


def pooled_sd(groups) -> float:
    """Pooled standard deviation ``sqrt(sum (n_i - 1) sd_i^2 / sum (n_i - 1))`` of the
    groups (an iterable of arrays; NaN values skipped), NaN when no group has two values."""
    num, dof = 0.0, 0
    for g in groups:
        g = np.asarray(g, dtype=float)
        g = g[np.isfinite(g)]
        if g.size >= 2:
            num += float(np.sum((g - g.mean()) ** 2))
            dof += g.size - 1
    return math.sqrt(num / dof) if dof else math.nan


def bootstrap_groups(groups, statistic, resamples, seed):
    """Values of ``statistic`` over bootstrap resamples of the groups.

    Parameters
    ----------
    groups : list of (n_i,) ndarray
        The replicates of each group.
    statistic : callable
        ``statistic(list of arrays) -> float or (P,) array``; it may raise ``ValueError``
        or return NaN for a resample it cannot evaluate.
    resamples : int
        Number of resamples B.
    seed : int
        Seed of the generator (the same seed gives the same values).

    Returns
    -------
    (B', ...) ndarray
        The finite values (B' <= B: resamples that gave a NaN or raised are dropped).
    """
    rng = np.random.default_rng(seed)
    groups = [np.asarray(g, dtype=float) for g in groups]
    out = []
    for _ in range(resamples):
        sample = [g[rng.integers(0, g.size, g.size)] for g in groups]
        try:
            value = np.asarray(statistic(sample), dtype=float)
        except ValueError:
            continue
        if np.all(np.isfinite(value)):
            out.append(value)
    return np.array(out)


def percentile_interval(values, confidence=CONFIDENCE, axis=0):
    """The percentile interval ``(low, high)`` holding ``confidence`` of ``values`` (along
    ``axis``), NaN for no values."""
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        rest = values.shape[:axis] + values.shape[axis + 1:]
        nan = np.full(rest, math.nan) if rest else math.nan
        return nan, nan
    tail = 100.0 * 0.5 * (1.0 - confidence)
    low, high = np.percentile(values, [tail, 100.0 - tail], axis=axis)
    return low, high
