"""Bažant's size-effect law fitted to nominal strengths, with parameter uncertainty.

``sigma_N(D) = B f_t / sqrt(1 + D / D0) + sigma_r``

``B f_t`` (one parameter, ``sigma0``) is the strength of a vanishingly small specimen,
``D0`` the transitional size, ``sigma_r`` the residual strength of a very large one (the
asymptote; 0 in the plain law, which tends to zero as ``D^-1/2``).  The plain law is
linear in ``D`` after ``Y = sigma_N^-2 = a + b D`` (``a = sigma0^-2``,
``b = a / D0``), which gives the start values; the final values come from nonlinear
least squares (scipy ``curve_fit``) with standard errors from the covariance scaled by
the residual variance.  With as many points as parameters the fit is exact and the
errors are NaN.  The law tends to a constant strength as ``D0 -> inf``; when the data are
fitted at least as well by a constant as by any finite ``D0`` (no size effect), the fit
is that constant, ``D0 = inf``.

:func:`fit_replicates` fits several replicates per diameter: each point weighted by
``1 / sd_D^2``, ``sd_D`` the scatter of its diameter's replicates (the pooled scatter of all
diameters where a diameter has one replicate or none), and 95 % confidence intervals of
the parameters, of the law and of its fall from the smallest to the largest diameter by
the percentile bootstrap over replicates (:mod:`ctdem.report.statistics`).

References
----------
Z. P. Bažant, "Size effect in blunt fracture: concrete, rock, metal", J. Eng. Mech.
110 (1984) 518-535.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import warnings

import numpy as np
from scipy.optimize import OptimizeWarning, curve_fit, minimize_scalar

from ctdem.errors import InputError
from ctdem.report.statistics import (
    CONFIDENCE,
    bootstrap_groups,
    group_by,
    percentile_interval,
    pooled_sd,
)

__all__ = ["BOOTSTRAP_RESAMPLES", "BOOTSTRAP_SEED", "SizeEffectFit", "bazant", "fall_percent",
           "fit_size_effect", "fit_replicates",
           "size_effect_sentence"]

#: Bootstrap resamples of the replicate fit: 1000 or more for a 95 % percentile interval
#: (Efron & Tibshirani 1993, sect. 13.3); 2000 take about a second (the fit is small).
BOOTSTRAP_RESAMPLES = 2000
#: Seed of the bootstrap, fixed so that the report is reproducible.
BOOTSTRAP_SEED = 20240613

log = logging.getLogger(__name__)


def bazant(D, sigma0, D0, sigma_r=0.0):
    """``sigma0 / sqrt(1 + D / D0) + sigma_r`` (any consistent units; ``D0 = inf``: the
    constant ``sigma0 + sigma_r``)."""
    return sigma0 / np.sqrt(1.0 + np.asarray(D, dtype=float) / D0) + sigma_r


def _bazant_k(D, sigma0, inv_D0, sigma_r):
    """The law in the inverse transitional size ``inv_D0 = 1 / D0`` (0: a constant)."""
    return sigma0 / np.sqrt(1.0 + np.asarray(D, dtype=float) * inv_D0) + sigma_r


def fall_percent(sigma0, D0, sigma_r, D_small, D_large):
    """How much the law falls from ``D_small`` to ``D_large``, in percent of its value at
    ``D_small``: ``100 (1 - sigma_N(D_large) / sigma_N(D_small))`` (0 for ``D0 = inf``)."""
    return 100.0 * (1.0 - bazant(D_large, sigma0, D0, sigma_r)
                    / bazant(D_small, sigma0, D0, sigma_r))


@dataclasses.dataclass
class SizeEffectFit:
    """Result of :func:`fit_size_effect` or :func:`fit_replicates` (units of the inputs: mm
    and MPa).

    Attributes
    ----------
    model : str
        ``"bazant"`` or ``"bazant_residual"``.
    params, errors : dict of str to float
        ``sigma0`` (= B f_t), ``D0``, ``sigma_r`` and their standard errors.
    rms : float
        Root-mean-square misfit.
    points : int
    cov : (P, P) ndarray or None
        Covariance of the fitted parameters (``sigma0, D0[, sigma_r]``); None when the
        fit is exactly determined or a constant.
    D_range : (float, float)
        The smallest and largest diameter fitted.
    weighting : str
        How the points were weighted, in words.
    boot : (B', 4) ndarray or None
        :func:`fit_replicates`' bootstrap values of ``sigma0, 1/D0, sigma_r`` and the fall
        in percent (:func:`fall_percent` over ``D_range``); None without a bootstrap.
    boot_note : str
        Why there is no bootstrap, or how many resamples it used.
    """

    model: str
    params: dict
    errors: dict
    rms: float
    points: int
    cov: np.ndarray | None = None
    D_range: tuple = (math.nan, math.nan)
    weighting: str = "unweighted"
    boot: np.ndarray | None = None
    boot_note: str = "no bootstrap"

    def band(self, D, level=1.0, samples=400, seed=0):
        """Pointwise band of the fitted law at ``D``: the bootstrap's percentile interval
        at :data:`~ctdem.report.statistics.CONFIDENCE` when there is a bootstrap, else
        ``level`` standard deviations of the law over parameters drawn from a normal
        distribution with the fit's covariance (``samples`` draws, ``seed``).

        Returns
        -------
        (lower, upper) : tuple of ndarray, or None without either
        """
        if self.boot is not None:
            curves = _bazant_k(np.asarray(D, dtype=float)[None, :], self.boot[:, :1],
                               self.boot[:, 1:2], self.boot[:, 2:3])
            return percentile_interval(curves, axis=0)
        if self.cov is None:
            return None
        rng = np.random.default_rng(seed)
        mean = [self.params["sigma0"], self.params["D0"]]
        if self.cov.shape[0] == 3:
            mean.append(self.params["sigma_r"])
        draws = rng.multivariate_normal(mean, self.cov, size=samples)
        draws = draws[draws[:, 1] > 0]
        curves = np.array([bazant(D, *p) for p in draws])
        centre = self(D)
        spread = level * curves.std(axis=0)
        return centre - spread, centre + spread

    def __call__(self, D):
        return bazant(D, self.params["sigma0"], self.params["D0"], self.params["sigma_r"])

    @property
    def fall(self) -> float:
        """The fall of the fitted law from the smallest to the largest diameter, in %."""
        return float(fall_percent(self.params["sigma0"], self.params["D0"],
                                  self.params["sigma_r"], *self.D_range))

    def intervals(self) -> dict:
        """Bootstrap percentile intervals ``(low, high)`` of ``sigma0``, ``D0``, ``sigma_r``
        and ``fall`` (NaN without a bootstrap; ``D0`` from that of ``1/D0``, so a high end
        of ``inf`` means the resamples include a constant strength)."""
        if self.boot is None or not len(self.boot):
            return {k: (math.nan, math.nan) for k in ("sigma0", "D0", "sigma_r", "fall")}
        low, high = percentile_interval(self.boot, axis=0)
        with np.errstate(divide="ignore"):
            d0 = (float(1.0 / high[1]), float(1.0 / low[1]))
        sigma_r = (float(low[2]), float(high[2])) if self.model == "bazant_residual" \
            else (math.nan, math.nan)
        return {"sigma0": (float(low[0]), float(high[0])), "D0": d0, "sigma_r": sigma_r,
                "fall": (float(low[3]), float(high[3]))}

    def rows(self) -> list[dict]:
        """One row per parameter and one for the fall over the diameters, for a table."""
        names = {"sigma0": ("B f_t", "MPa"), "D0": ("D0", "mm"), "sigma_r": ("sigma_r", "MPa")}
        ci = self.intervals()
        common = {"model": self.model, "points": self.points, "rms_MPa": self.rms}
        rows = [{"parameter": names[k][0], "value": self.params[k], "std_error": self.errors[k],
                 "ci95_low": ci[k][0], "ci95_high": ci[k][1], "unit": names[k][1], **common}
                for k in ("sigma0", "D0", "sigma_r")]
        D_small, D_large = self.D_range
        rows.append({"parameter": f"fall D {D_small:g}-{D_large:g} mm", "value": self.fall,
                     "std_error": math.nan, "ci95_low": ci["fall"][0],
                     "ci95_high": ci["fall"][1], "unit": "%", **common})
        return rows


#: Range of D0 the least-squares search covers, as multiples of the smallest and largest
#: diameter: below 1e-3 D_min the law is a power law D^-1/2 over the fitted range, above
#: 1e4 D_max it falls by less than 50 (D_max - D_min) / D0 < 0.005 % (a constant) there.
D0_SEARCH = (1e-3, 1e4)
#: Grid points of the search in 1/D0 (log-spaced, plus 1/D0 = 0), refined by Brent's method.
D0_GRID_POINTS = 120


def _profile(D, s, w, inv_D0, model):
    """Best amplitudes and weighted misfit for each ``inv_D0`` (the law is linear in
    ``sigma0`` and ``sigma_r``, both >= 0): ``(sigma0, sigma_r, sse)``, arrays over inv_D0."""
    g = 1.0 / np.sqrt(1.0 + D[:, None] * np.atleast_1d(inv_D0)[None, :])
    wg, wgg, wgs = (w[:, None] * g).sum(0), (w[:, None] * g * g).sum(0), \
        (w[:, None] * g * s[:, None]).sum(0)
    ws, wss, w1 = float(np.sum(w * s)), float(np.sum(w * s * s)), float(np.sum(w))
    plain = wgs / wgg  # sigma_r = 0
    sse_plain = wss - wgs * plain
    if model != "bazant_residual":
        return plain, np.zeros_like(plain), sse_plain
    det = wgg * w1 - wg * wg
    with np.errstate(divide="ignore", invalid="ignore"):
        a = (wgs * w1 - wg * ws) / det
        c = (wgg * ws - wg * wgs) / det
    sse_free = wss - a * wgs - c * ws
    sse_const = wss - ws * ws / w1  # sigma0 = 0: the constant sigma_r
    free_ok = (a >= 0) & (c >= 0) & np.isfinite(sse_free)
    sse = np.where(free_ok, sse_free, np.minimum(sse_plain, sse_const))
    sigma0 = np.where(free_ok, a, np.where(sse_plain <= sse_const, plain, 0.0))
    sigma_r = np.where(free_ok, c, np.where(sse_plain <= sse_const, 0.0, ws / w1))
    return sigma0, sigma_r, sse


def _best_law(D, s, sd, model):
    """``(sigma0, D0, sigma_r)`` of least weighted squares: a log grid in 1/D0 over
    :data:`D0_SEARCH` and 1/D0 = 0 (the constant, ``D0 = inf``), refined by Brent's method
    around the best grid point; the constant when nothing beats it."""
    w = np.ones_like(s) if sd is None else 1.0 / np.asarray(sd, dtype=float) ** 2
    lo, hi = 1.0 / (D0_SEARCH[1] * D.max()), 1.0 / (D0_SEARCH[0] * D.min())
    grid = np.concatenate([[0.0], np.geomspace(lo, hi, D0_GRID_POINTS)])
    sse = _profile(D, s, w, grid, model)[2]
    best = int(np.argmin(sse))
    inv_D0 = 0.0
    if best > 0:
        bracket = np.log(grid[[max(best - 1, 1), min(best + 1, grid.size - 1)]])
        res = minimize_scalar(lambda u: float(_profile(D, s, w, math.exp(u), model)[2][0]),
                              bounds=tuple(bracket), method="bounded")
        inv_D0 = math.exp(res.x) if res.fun < sse[best] else grid[best]
        if sse[0] <= min(res.fun, sse[best]):
            inv_D0 = 0.0
    sigma0, sigma_r, _ = _profile(D, s, w, inv_D0, model)
    D0 = math.inf if inv_D0 == 0.0 else 1.0 / inv_D0
    return float(sigma0[0]), D0, float(sigma_r[0])


def _least_squares(D, s, model, sd):
    """``(popt, pcov)`` of the law (``sigma0, D0[, sigma_r]``): the optimum of
    :func:`_best_law`, the covariance from curve_fit started there (NaN for the constant,
    ``D0 = inf``, or an optimum on a bound).

    Raises
    ------
    RuntimeError
        When curve_fit does not converge.
    """
    sigma0, D0, sigma_r = _best_law(D, s, sd, model)
    n_par = 3 if model == "bazant_residual" else 2
    popt = np.array([sigma0, D0, sigma_r][:n_par])
    if not math.isfinite(D0) or sigma0 <= 0 or (n_par == 3 and sigma_r <= 0):
        return popt, np.full((n_par, n_par), np.nan)
    if n_par == 3:
        f = bazant
    else:
        def f(D, sigma0, D0):
            return bazant(D, sigma0, D0)
    with warnings.catch_warnings():  # exactly determined: no covariance, said by the caller
        warnings.simplefilter("ignore", OptimizeWarning)
        popt, pcov = curve_fit(f, D, s, p0=popt, sigma=sd, maxfev=20000)
    return popt, pcov


def _points(D_mm, sigma_MPa, sigma_weights=None):
    """The finite, positive points as arrays, and their weights' standard deviations."""
    D = np.asarray(D_mm, dtype=float)
    s = np.asarray(sigma_MPa, dtype=float)
    ok = np.isfinite(D) & np.isfinite(s) & (s > 0)
    distinct = np.unique(D[ok]).size
    if distinct < 2:
        raise InputError(None, "D_mm", f"{distinct} distinct diameter(s) with a strength",
                         "run at least two diameters (specimen.diameters_mm) for a size-effect fit")
    sd = None if sigma_weights is None else np.asarray(sigma_weights, dtype=float)[ok]
    return D[ok], s[ok], sd, distinct


def fit_size_effect(D_mm, sigma_MPa, model="auto", sigma_weights=None) -> SizeEffectFit:
    """Fit the size-effect law to strengths against diameter.

    Parameters
    ----------
    D_mm, sigma_MPa : (K,) array_like
        Diameters and nominal strengths (replicates allowed).
    model : {"auto", "bazant", "bazant_residual"}
        ``auto`` adds the residual term from 4 distinct diameters on.
    sigma_weights : (K,) array_like, optional
        Standard deviations of the strengths (for weighting).

    Returns
    -------
    SizeEffectFit

    Raises
    ------
    InputError
        With fewer than two distinct diameters.

    Examples
    --------
    >>> fit = fit_size_effect([50, 100, 200], [3.0, 2.5, 2.0], model="bazant")
    >>> round(fit.params["D0"], 1) > 0
    True
    """
    D, s, weights, distinct = _points(D_mm, sigma_MPa, sigma_weights)
    if model == "auto":
        model = "bazant_residual" if distinct >= 4 else "bazant"
    n_par = 3 if model == "bazant_residual" else 2
    try:
        popt, pcov = _least_squares(D, s, model, weights)
    except RuntimeError as exc:  # no convergence of the covariance's refit: the optimum
        log.warning("size-effect fit: no covariance (%s)", exc)
        popt, pcov = np.array(_best_law(D, s, weights, model)[:n_par]), \
            np.full((n_par, n_par), np.nan)
    params = {"sigma0": float(popt[0]), "D0": float(popt[1]),
              "sigma_r": float(popt[2]) if n_par == 3 else 0.0}
    resid = s - bazant(D, params["sigma0"], params["D0"], params["sigma_r"])
    dof = D.size - n_par
    good = dof > 0 and np.all(np.isfinite(pcov))
    err = np.sqrt(np.abs(np.diag(pcov))) if good else np.full(n_par, np.nan)
    errors = {"sigma0": float(err[0]), "D0": float(err[1]),
              "sigma_r": float(err[2]) if n_par == 3 else math.nan}  # fixed at 0
    return SizeEffectFit(model, params, errors, float(np.sqrt(np.mean(resid**2))), int(D.size),
                         np.asarray(pcov) if good else None, (float(D.min()), float(D.max())),
                         "unweighted" if weights is None else "weighted by the given sd")


def _replicate_weights(groups):
    """The sd of each diameter's points for weighting, and the weighting in words."""
    pooled = pooled_sd(groups.values())
    sd = {}
    for D, g in groups.items():
        own = float(np.std(g, ddof=1)) if g.size >= 2 else math.nan
        sd[D] = own if own > 0 else pooled
    if not (pooled > 0):
        return None, ("unweighted: no diameter has two different replicates, so there is "
                      "no scatter to weight by")
    took = [f"{D:g}" for D, g in groups.items() if not (g.size >= 2 and np.std(g) > 0)]
    text = "weights 1/sd_D^2, sd_D the scatter of the replicates of each diameter"
    if took:
        text += (f"; the pooled sd ({pooled:.3g} MPa) for D = {', '.join(took)} mm "
                 "(one replicate or no scatter)")
    return sd, text


def fit_replicates(D_mm, sigma_MPa, model="auto", resamples=BOOTSTRAP_RESAMPLES,
                   seed=BOOTSTRAP_SEED) -> SizeEffectFit:
    """Fit the size-effect law to replicates, weighted by each diameter's scatter, with
    bootstrap confidence intervals.

    Each point is weighted by ``1 / sd_D^2`` (:func:`_replicate_weights`: the pooled sd
    where a diameter has one replicate or none of scatter); the weights stay those of the
    data in every resample (a resample that repeats one replicate would otherwise weigh
    its diameter infinitely).  The bootstrap draws the replicates of each diameter with
    replacement, refits and keeps ``sigma0``, ``1/D0``, ``sigma_r`` and the fall of the law
    from the smallest to the largest diameter; their percentile intervals are
    :meth:`SizeEffectFit.intervals`.  A diameter with one replicate adds no spread to the
    bootstrap, so without any replicates there is no bootstrap.

    Parameters
    ----------
    D_mm, sigma_MPa : (K,) array_like
        Diameter and nominal strength of every replicate.
    model : {"auto", "bazant", "bazant_residual"}
        As :func:`fit_size_effect`.
    resamples : int
        Bootstrap resamples (:data:`BOOTSTRAP_RESAMPLES`).
    seed : int
        Bootstrap seed (:data:`BOOTSTRAP_SEED`).

    Returns
    -------
    SizeEffectFit

    Raises
    ------
    InputError
        With fewer than two distinct diameters.
    """
    D, s, _, distinct = _points(D_mm, sigma_MPa)
    groups = group_by(D, s)
    sd_of, weighting = _replicate_weights(groups)
    sd = None if sd_of is None else np.array([sd_of[float(d)] for d in D])
    fit = fit_size_effect(D, s, model=model, sigma_weights=sd)
    fit.weighting = weighting
    if all(g.size < 2 for g in groups.values()):
        fit.boot_note = "no bootstrap: one replicate per diameter"
        return fit
    diameters = list(groups)
    D_rep = np.concatenate([np.full(g.size, d) for d, g in groups.items()])
    sd_rep = None if sd_of is None else np.array([sd_of[d] for d in D_rep])

    def refit(sample):
        sigma0, D0, sigma_r = _best_law(D_rep, np.concatenate(sample), sd_rep, fit.model)
        return [sigma0, 1.0 / D0, sigma_r,
                fall_percent(sigma0, D0, sigma_r, diameters[0], diameters[-1])]

    fit.boot = bootstrap_groups(list(groups.values()), refit, resamples, seed)
    fit.boot_note = (f"{len(fit.boot)} bootstrap resamples of the replicates within each "
                     f"diameter (seed {seed}; {resamples - len(fit.boot)} could not be fitted); "
                     f"{100 * CONFIDENCE:g} % percentile intervals")
    if not len(fit.boot):
        fit.boot = None
    return fit


def size_effect_sentence(fit, why_no_fit="") -> str:
    """The report's one sentence on the size effect.

    ``sigma_max falls by X % (95 % CI a to b %) from D = ... to D = ... mm`` (the fall of
    the fitted law, its bootstrap interval), or that the data do not resolve a size effect:
    the interval contains 0, there is no interval, or no fit (``why_no_fit`` says why).

    Parameters
    ----------
    fit : SizeEffectFit or None
    why_no_fit : str
        The reason when ``fit`` is None: its first sentence is quoted (the report gives the
        rest below the sentence).
    """
    if fit is None:
        reason = why_no_fit.split(". ")[0].rstrip(".")
        if reason.lower().startswith("no size-effect fit: "):
            reason = reason[len("no size-effect fit: "):]
        return f"The data do not resolve a size effect: no size-effect fit ({reason})."
    D_small, D_large = fit.D_range
    span = f"from D = {D_small:g} to D = {D_large:g} mm"
    low, high = fit.intervals()["fall"]
    level = f"{100 * CONFIDENCE:g} %"
    if not (math.isfinite(low) and math.isfinite(high)):
        return (f"The data do not resolve a size effect: the fitted sigma_max falls by "
                f"{fit.fall:.1f} % {span}, without a confidence interval ({fit.boot_note}).")
    if low <= 0.0:
        return (f"The data do not resolve a size effect: the fitted sigma_max falls by "
                f"{fit.fall:.1f} % {span}, but its {level} CI ({low:.1f} to {high:.1f} %) "
                "contains 0.")
    return f"sigma_max falls by {fit.fall:.1f} % ({level} CI {low:.1f} to {high:.1f} %) {span}."
