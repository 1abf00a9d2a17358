"""The quasi-static limit of sigma_max, extrapolated over the loading rate.

A preset's error is measured against the reference setting, itself a run at a finite
loading rate. How far the reference is from the converged (quasi-static) value follows from
the rate ladder of the trade study: the same discs at several rates, each setting's mean
error against the reference over the seeds. With ``x = v / v_ref`` the strength is modelled
as ``sigma(v) = sigma_0 (1 + b x^p)``, so the errors against the reference are

``e(x) = (1 + b x^p) / (1 + b) - 1``

and the reference's own error against the limit is ``b``. The exponent is bounded below by
1: a response that is smooth in the rate approaches its limit at least linearly (p < 1
would be an infinite slope at rest). The fit is weighted by each setting's standard error.
At a fixed p the errors are linear in ``c = b / (1 + b)``, so c is solved exactly on a grid
of p and the best p is the grid's least chi-square. The standard error of ``b`` is its sd
over a bootstrap of the seeds (with a fixed generator seed). A straight line (p = 1) is
fitted beside it, with its chi-square, as the conservative check.
"""

from __future__ import annotations

import numpy as np

__all__ = ["reference_rate_bias", "P_BOUNDS", "BOOTSTRAP_DRAWS"]

#: bounds of the exponent p of the rate term
P_BOUNDS = (1.0, 4.0)
#: points of the exponent's grid over P_BOUNDS (steps of 0.001)
P_GRID = 3001
#: parametric bootstrap draws for the standard error of the reference's bias
BOOTSTRAP_DRAWS = 2000


def _profile(x, means, se, p_grid):
    """Weighted least squares of ``e = c (x^p - 1)``, ``c = b / (1 + b)``, for each row of
    ``means`` (draws x settings): linear in c at fixed p, so c is exact on every p of the
    grid and the best p is the grid's least chi-square. Returns ``(b, p, chi2)`` arrays."""
    z = x[None, :] ** p_grid[:, None] - 1.0  # (grid, settings)
    w = 1.0 / se ** 2
    zz = (w * z * z).sum(axis=1)  # (grid,)
    yz = means @ (w * z).T  # (draws, grid)
    c = yz / zz
    chi2 = (w * means * means).sum(axis=1)[:, None] - c * yz  # residual sum at the optimum
    best = np.argmin(chi2, axis=1)
    rows = np.arange(means.shape[0])
    c_best = c[rows, best]
    return c_best / (1.0 - c_best), p_grid[best], chi2[rows, best]


def _means(errors, seeds):
    """Each setting's mean and standard error of its errors on ``seeds`` (repeats count)."""
    means, ses = [], []
    for per_seed in errors:
        v = np.asarray([per_seed[s] for s in seeds if s in per_seed], float)
        means.append(v.mean() if v.size else np.nan)
        ses.append(v.std(ddof=1) / np.sqrt(v.size) if v.size > 1 else np.nan)
    return np.asarray(means), np.asarray(ses)


def reference_rate_bias(rates_m_s, errors, reference_rate_m_s, seed=0,
                        draws=BOOTSTRAP_DRAWS) -> dict:
    """The reference's relative error in sigma_max against the quasi-static limit.

    Parameters
    ----------
    rates_m_s : array_like
        Loading rate of each setting of the ladder [m/s] (the reference's not among them).
    errors : list of dict
        Per setting, ``{seed: relative error of sigma_max against the reference on that
        seed}``. A setting's mean over its seeds, weighted by its standard error, enters the
        fit.
    reference_rate_m_s : float
        The reference's loading rate [m/s].
    seed : int
        Seed of the bootstrap's generator (the result is deterministic).
    draws : int
        Bootstrap draws.

    Returns
    -------
    dict
        ``bias`` (b: the reference's relative error against the limit, signed), ``se`` (its
        sd over the bootstrap), ``bias_p95`` (the 95th percentile of |b| over the draws),
        ``p``, ``chi2`` and ``dof`` of the fit, ``linear_bias``, ``linear_se`` and
        ``linear_chi2`` of the p = 1 fit, ``points`` (the ladder's size) and ``seeds``.

    Notes
    -----
    Every setting's error on a seed is against the same reference run, so the errors of one
    seed are correlated through the reference's own chaotic draw. The bootstrap therefore
    resamples seeds, not means: the seeds are grouped by the settings they were run with
    (the trade study runs the slow rates on fewer seeds), each group resampled with
    replacement, and every setting's mean recomputed on the drawn seeds; the weights stay
    the measured standard errors.

    Raises
    ------
    ValueError
        Fewer than three settings, a rate not above the reference's, or a setting with fewer
        than two seeds.
    """
    x = np.asarray(rates_m_s, float) / float(reference_rate_m_s)
    if x.size < 3 or x.size != len(errors):
        raise ValueError("the rate ladder needs at least three settings with errors each")
    everyone = sorted({s for per_seed in errors for s in per_seed})
    mean, se = _means(errors, everyone)
    if np.any(x <= 1.0) or np.any(~np.isfinite(se)) or np.any(~(se > 0)):
        raise ValueError("every ladder rate must exceed the reference's, and every setting "
                         "needs errors on at least two seeds that differ")
    groups = {}
    for s in everyone:
        groups.setdefault(tuple(s in per_seed for per_seed in errors), []).append(s)
    rng = np.random.default_rng(seed)
    drawn = [mean]
    for _ in range(int(draws)):
        seeds = [s for members in groups.values()
                 for s in rng.choice(members, size=len(members), replace=True)]
        drawn.append(_means(errors, seeds)[0])
    drawn = np.vstack(drawn)
    p_grid = np.linspace(P_BOUNDS[0], P_BOUNDS[1], P_GRID)
    b, p, chi2 = _profile(x, drawn, se, p_grid)
    b_lin, _, chi2_lin = _profile(x, drawn, se, np.array([1.0]))
    return {"bias": float(b[0]), "se": float(b[1:].std(ddof=1)),
            "bias_p95": float(np.percentile(np.abs(b[1:]), 95)), "p": float(p[0]),
            "chi2": float(chi2[0]), "dof": int(x.size - 2), "linear_bias": float(b_lin[0]),
            "linear_se": float(b_lin[1:].std(ddof=1)), "linear_chi2": float(chi2_lin[0]),
            "points": int(x.size), "seeds": len(everyone)}
