"""Bažant's size-effect law fitted to nominal strengths, with parameter uncertainty.

``sigma_N(D) = B f_t / sqrt(1 + D / D0) + sigma_r``

``B f_t`` (one parameter, ``sigma0``) is the strength of a vanishingly small specimen,
``D0`` the transitional size, ``sigma_r`` the residual strength of a very large one (the
asymptote; 0 in the plain law, which tends to zero as ``D^-1/2``).  The plain law is
linear in ``D`` after ``Y = sigma_N^-2 = a + b D`` (``a = sigma0^-2``,
``b = a / D0``), which gives the start values; the final values come from nonlinear
least squares (scipy ``curve_fit``) with standard errors from the covariance scaled by
the residual variance.  With as many points as parameters the fit is exact and the
errors are NaN.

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
from scipy.optimize import OptimizeWarning, curve_fit

from ctdem.errors import InputError

__all__ = ["SizeEffectFit", "bazant", "fit_size_effect"]

log = logging.getLogger(__name__)


def bazant(D, sigma0, D0, sigma_r=0.0):
    """``sigma0 / sqrt(1 + D / D0) + sigma_r`` (any consistent units)."""
    return sigma0 / np.sqrt(1.0 + np.asarray(D, dtype=float) / D0) + sigma_r


@dataclasses.dataclass
class SizeEffectFit:
    """Result of :func:`fit_size_effect` (units of the inputs: mm and MPa).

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
        fit is exactly determined.
    """

    model: str
    params: dict
    errors: dict
    rms: float
    points: int
    cov: np.ndarray | None = None

    def band(self, D, level=1.0, samples=400, seed=0):
        """Pointwise spread (``level`` standard deviations) of the fitted law at ``D``.

        Parameters are drawn from a normal distribution with the fit's covariance.

        Returns
        -------
        (lower, upper) : tuple of ndarray, or None without a covariance
        """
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

    def rows(self) -> list[dict]:
        """One row per parameter, for a table."""
        names = {"sigma0": ("B f_t", "MPa"), "D0": ("D0", "mm"), "sigma_r": ("sigma_r", "MPa")}
        return [{"parameter": names[k][0], "value": self.params[k], "std_error": self.errors[k],
                 "unit": names[k][1], "model": self.model, "points": self.points,
                 "rms_MPa": self.rms} for k in ("sigma0", "D0", "sigma_r")]


def _start(D, s):
    Y = 1.0 / s**2
    if np.ptp(D) > 0:
        b, a = np.polyfit(D, Y, 1)
    else:
        a, b = float(Y.mean()), 0.0
    if a <= 0 or b <= 0:  # strength not falling with size: a very large D0
        return float(np.max(s)), float(10 * np.max(D))
    return 1.0 / math.sqrt(a), a / b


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
    D = np.asarray(D_mm, dtype=float)
    s = np.asarray(sigma_MPa, dtype=float)
    ok = np.isfinite(D) & np.isfinite(s) & (s > 0)
    D, s = D[ok], s[ok]
    distinct = np.unique(D).size
    if distinct < 2:
        raise InputError(None, "D_mm", f"{distinct} distinct diameter(s) with a strength",
                         "run at least two diameters (specimen.diameters_mm) for a size-effect fit")
    if model == "auto":
        model = "bazant_residual" if distinct >= 4 else "bazant"
    s0, d0 = _start(D, s)
    weights = None if sigma_weights is None else np.asarray(sigma_weights, dtype=float)[ok]
    if model == "bazant_residual":
        f = bazant
        p0 = [s0 * 0.8, d0, 0.2 * float(s.min())]
        bounds = ([0.0, 1e-6, 0.0], [np.inf, np.inf, np.inf])
    else:
        def f(D, sigma0, D0):
            return bazant(D, sigma0, D0)
        p0 = [s0, d0]
        bounds = ([0.0, 1e-6], [np.inf, np.inf])
    n_par = len(p0)
    try:
        with warnings.catch_warnings():  # exactly determined: no covariance, said below
            warnings.simplefilter("ignore", OptimizeWarning)
            popt, pcov = curve_fit(f, D, s, p0=p0, sigma=weights, bounds=bounds, maxfev=20000)
    except RuntimeError as exc:  # no convergence: keep the linearised start
        log.warning("size-effect fit did not converge (%s); using the linearised law", exc)
        popt, pcov = np.array(p0), np.full((n_par, n_par), np.nan)
    resid = s - f(D, *popt)
    dof = D.size - n_par
    if dof > 0 and np.all(np.isfinite(pcov)):
        err = np.sqrt(np.abs(np.diag(pcov)))
    else:
        err = np.full(n_par, np.nan)
    params = {"sigma0": float(popt[0]), "D0": float(popt[1]),
              "sigma_r": float(popt[2]) if n_par == 3 else 0.0}
    errors = {"sigma0": float(err[0]), "D0": float(err[1]),
              "sigma_r": float(err[2]) if n_par == 3 else math.nan}  # fixed at 0
    cov = np.asarray(pcov) if dof > 0 and np.all(np.isfinite(pcov)) else None
    return SizeEffectFit(model, params, errors, float(np.sqrt(np.mean(resid**2))), int(D.size),
                         cov)
