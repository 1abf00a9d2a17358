"""Strength and brittleness: nominal stress, the peak, the softening angle alpha, snap-back.

Definitions (fixed so that numbers compare across diameters):

* nominal splitting stress ``sigma = 2 P / (pi D L)``, L the out-of-plane length;
* the peak is the sample of largest P;
* ``alpha`` is the inclination to the horizontal of the initial softening branch of
  sigma (MPa) against CMOD/D (per mille by default, or percent), measured
  counter-clockwise from the softening direction back to the horizontal: the angle
  ``atan(-d sigma / d(CMOD/D))`` of a least-squares line (CMOD/D regressed on sigma, so a
  steep drop is well posed) through the post-peak samples whose stress lies between
  ``upper`` and ``lower`` times sigma_max (default 0.9 and 0.6), taken from the peak up
  to the first sample below ``lower``.  0 deg is a plateau, 90 deg a vertical drop, above
  90 deg CMOD closes while the stress falls (the disc unloads elastically, e.g. after a
  local failure under a loader); the larger alpha, the more brittle.  When fewer than
  two samples fall in the window the chord from the peak to the first sample below
  ``lower`` is used (recorded as ``alpha_method = "chord"``).
* snap-back: after the peak, the top displacement v falls back by more than
  ``tolerance`` times v at the peak while CMOD keeps growing.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["nominal_stress", "peak_index", "softening_angle", "snap_back", "CMOD_UNITS"]

CMOD_UNITS = {"percent": 100.0, "permille": 1000.0}


def nominal_stress(P, diameter_m, thickness_m):
    """Nominal splitting stress ``2 P / (pi D L)`` in Pa.

    Parameters
    ----------
    P : array_like
        Force in N.
    diameter_m, thickness_m : float
        Disc diameter D and out-of-plane length L in m.

    Returns
    -------
    ndarray
        Stress in Pa.

    Examples
    --------
    >>> round(float(nominal_stress(1000.0, 0.05, 0.001)) / 1e6, 4)
    12.7324
    """
    return 2.0 * np.asarray(P, dtype=float) / (math.pi * diameter_m * thickness_m)


def peak_index(P) -> int:
    """Index of the largest force (the first one if several are equal)."""
    return int(np.argmax(np.asarray(P, dtype=float)))


def softening_angle(sigma_pa, cmod_m, diameter_m, *, upper=0.9, lower=0.6, unit="permille"):
    """Brittleness angle alpha of the initial softening branch.

    Parameters
    ----------
    sigma_pa, cmod_m : (K,) array_like
        Nominal stress (Pa) and CMOD (m) over time.
    diameter_m : float
        D in m.
    upper, lower : float
        Fit window as fractions of sigma_max, ``1 >= upper > lower > 0``.
    unit : {"permille", "percent"}
        Unit of CMOD/D on the abscissa; sigma is in MPa.

    Returns
    -------
    dict
        ``alpha_deg`` (NaN when the curve never softens below ``upper``), ``slope``
        (MPa per unit of CMOD/D), ``method`` ("fit", "chord" or "none"), ``points``
        (samples used), ``window`` (the CMOD/D range used, in ``unit``).
    """
    sigma = np.asarray(sigma_pa, dtype=float) / 1e6
    x = np.asarray(cmod_m, dtype=float) / diameter_m * CMOD_UNITS[unit]
    ipk = peak_index(sigma)
    smax = sigma[ipk]
    post = np.arange(ipk + 1, len(sigma))
    result = {"alpha_deg": math.nan, "slope": math.nan, "method": "none", "points": 0,
              "window": [math.nan, math.nan]}
    if smax <= 0 or post.size == 0:
        return result
    below = post[sigma[post] < lower * smax]
    stop = below[0] if below.size else len(sigma) - 1
    seg = np.arange(ipk + 1, stop + 1)
    in_window = seg[(sigma[seg] <= upper * smax) & (sigma[seg] >= lower * smax)]
    if in_window.size >= 2 and np.ptp(sigma[in_window]) > 0:
        # Regress CMOD/D on sigma (sigma falls through the window; CMOD may barely move on a
        # steep drop, or move back): the direction of softening is (dx/dsigma * -1, -1).
        dx, dsigma = -float(np.polyfit(sigma[in_window], x[in_window], 1)[0]), -1.0
        used, method = in_window, "fit"
    elif below.size:
        dx, dsigma = float(x[stop] - x[ipk]), float(sigma[stop] - smax)
        used, method = np.array([ipk, stop]), "chord"
    else:
        return result
    # Angle of the softening direction (dx, dsigma) below the horizontal: beyond 90 deg
    # when CMOD fell back while the stress fell.
    alpha = math.degrees(math.atan2(-dsigma, dx))
    slope = dsigma / dx if dx != 0 else -math.inf
    return {"alpha_deg": float(alpha), "slope": float(slope), "method": method,
            "points": int(used.size), "window": [float(x[used].min()), float(x[used].max())]}


def snap_back(v_m, cmod_m, *, tolerance=0.005):
    """Whether the post-peak branch snaps back (v decreases while CMOD grows).

    Parameters
    ----------
    v_m, cmod_m : (K,) array_like
        Top displacement and CMOD over time (m), peak included.
    tolerance : float
        Smallest fall-back of v that counts, as a fraction of the largest v reached.

    Returns
    -------
    dict
        ``snap_back`` (bool) and ``snap_back_dv_m``, the largest fall of v below
        its running maximum at a sample where CMOD is above its value at that maximum.

    Examples
    --------
    >>> snap_back([0, 1, 2, 1.5, 1.0], [0, 0.1, 0.2, 0.5, 0.9])["snap_back"]
    True
    """
    v = np.asarray(v_m, dtype=float)
    c = np.asarray(cmod_m, dtype=float)
    if v.size < 2:
        return {"snap_back": False, "snap_back_dv_m": 0.0}
    best = np.maximum.accumulate(v)
    at_best = np.zeros(v.size, dtype=int)
    for k in range(1, v.size):  # index of the running maximum
        at_best[k] = k if v[k] >= best[k - 1] else at_best[k - 1]
    fall = np.where(c > c[at_best], best - v, 0.0)
    dv = float(fall.max())
    scale = float(np.abs(v).max()) or 1.0
    return {"snap_back": bool(dv > tolerance * scale), "snap_back_dv_m": dv}
