"""Fracture process zone: width from the displacement jump at mid-height, crack displacements.

Method (the same words are in the report and in the config schema):

1. Take the specimen particles whose initial centre lies in the horizontal strip
   ``|y0| < strip/2`` at mid-height and inside the central ``1 - 2 edge`` part of the
   chord (the circumference is left out).
2. Fit their horizontal displacement by least squares with a uniform deformation plus a
   smeared jump that may vary linearly along the strip's height (the two halves of a split
   disc turn apart): ``ux = a + b x + c y + (J + K y) ramp(x)``, with
   ``ramp(x) = clip(2 (x - xc) / w, -1, 1) / 2``.  The ramp centre ``xc`` and width ``w``
   are searched coarse to fine (centres every D/100 and 24 geometric widths from one bin
   to :data:`WIDTH_BOUND_OVER_D` D, then ``bin`` steps around the best, then a tenth of a
   bin); ``a, b, c, J, K`` are linear.  ``w`` is the FPZ width, ``J`` the crack opening
   across it at mid-height.
3. Loose particles (fragments whose bonds all broke) move by more than the crack opens and
   would drag a least-squares fit: a particle whose residual exceeds both ``loose`` robust
   standard deviations (1.4826 x the median absolute deviation) and the jump ``|J|`` itself
   is left out, and the fit repeated until no more are (at most four passes).
4. The jump counts only if ``J > 0``, the ramp explains at least ``threshold`` of the
   variance left by the uniform part alone, and ``w`` stays below the search bound;
   otherwise the width is NaN (no localized zone).
5. A crack that crosses the strip at an angle shows in a vertical ramp as wide as the
   distance it travels across the strip.  Its inclination is read from where it is: the
   median line ``x = x_c + s y`` through the midpoints of the bonds broken by that state in
   the strip (:func:`crack_slope`).  The fit is repeated in the sheared coordinate
   ``x - s y`` (``ramp(x - s y)``: the zone runs along the crack, ``w`` is still its
   horizontal width at mid-height) and kept where it explains more than the vertical ramp
   (:func:`zone_fit`).  The inclination is not fitted to ux: over all angles that turns two
   parallel cracks into one inclined sharp one (BENCHMARKS.md).

The crack opening (normal, omega) and sliding (tangential, delta) at any state are the
jumps ``J`` of ux and of uy at mid-height, fitted with the same basis and the zone
(``xc``, ``w`` and its inclination) found at the FPZ state.  The broken-bond band is the
width between the ``q`` and ``1 - q`` quantiles of the x of the broken bonds' midpoints in
the same strip, divided by ``1 - 2 q`` (exact for a uniform band).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["WIDTH_BOUND_OVER_D", "CRACK_SLOPE_BOUND_DEG", "ramp_basis", "fit_jump",
           "fpz_from_jump", "crack_slope", "zone_fit", "crack_displacements",
           "broken_bond_band"]

#: The widest ramp searched, over D.  A ramp the search would take wider is a smooth field,
#: not a localized zone.  D/4 cut off zones the fit finds inside D/3 and D/2 alike on the
#: sample's D = 30 mm discs, whose grains reach 10 mm (an 8.5 mm zone: BENCHMARKS.md).
WIDTH_BOUND_OVER_D = 1.0 / 3.0

#: The steepest crack inclination :func:`crack_slope` searches, from the loaded diameter
#: (degrees); the sample's discs cross the strip at up to 31 degrees (BENCHMARKS.md).
CRACK_SLOPE_BOUND_DEG = 45.0


def ramp_basis(x, xc, w):
    """``clip(2 (x - xc) / w, -1, 1) / 2``: a unit jump smeared linearly over width w."""
    return 0.5 * np.clip(2.0 * (np.asarray(x) - xc) / w, -1.0, 1.0)


def _design(x, y, xc, w):
    """Columns ``1, x, y, ramp, y ramp`` of the fit."""
    ramp = ramp_basis(x, xc, w)
    return np.column_stack([np.ones_like(x), x, y, ramp, y * ramp])


def fit_jump(x, y, u, xc, w):
    """Least-squares ``u = a + b x + c y + (J + K y) ramp(x; xc, w)``.

    Returns
    -------
    jump : float
        J, the jump at y = 0 (same unit as u).
    coef : ndarray
        ``a, b, c, J, K``.
    """
    coef, *_ = np.linalg.lstsq(_design(x, y, xc, w), u, rcond=None)
    return float(coef[3]), coef


def _grid_search(x, y, u, centres, widths):
    """Best (sse, xc, w, J) over a grid, vectorised over the centres."""
    base = np.column_stack([np.ones_like(x), x, y])
    # Project u and both ramp columns on the orthogonal complement of the uniform part and
    # solve the 2 x 2 normal equations of (J, K) for every centre at once.
    q, _ = np.linalg.qr(base)
    u_perp = u - q @ (q.T @ u)
    uu = float(u_perp @ u_perp)
    best = (np.inf, math.nan, math.nan, math.nan)
    for w in widths:
        R = ramp_basis(x[:, None], centres[None, :], w)          # (n, m)
        S = y[:, None] * R
        R = R - q @ (q.T @ R)
        S = S - q @ (q.T @ S)
        rr, rs, ss = (np.einsum("ij,ij->j", a, b) for a, b in ((R, R), (R, S), (S, S)))
        ur, us = u_perp @ R, u_perp @ S
        det = rr * ss - rs * rs
        ok = det > 1e-12 * np.maximum(rr * ss, 1e-300)
        safe = np.where(ok, det, 1.0)
        jump = np.where(ok, (ss * ur - rs * us) / safe, 0.0)
        turn = np.where(ok, (rr * us - rs * ur) / safe, 0.0)
        sse = uu - np.where(ok, jump * ur + turn * us, 0.0)
        k = int(np.argmin(sse))
        if sse[k] < best[0]:
            best = (float(sse[k]), float(centres[k]), float(w), float(jump[k]))
    return best, uu


def _search(x, y, u, diameter_m, half_m, bin_m):
    """Coarse-to-fine search of the ramp; returns (sse, xc, w, J), the uniform part's
    sse, and whether the coarse width hit the bound :data:`WIDTH_BOUND_OVER_D` D."""
    # Coarse to fine: centres every D/100 and 24 geometric widths, then the bin grid around
    # the best, then a tenth of a bin.
    coarse = max(bin_m, diameter_m / 100.0)
    w_max = WIDTH_BOUND_OVER_D * diameter_m
    widths = np.unique(np.r_[np.geomspace(bin_m, w_max, 24), w_max])
    (sse, xc, w, jump), total = _grid_search(
        x, y, u, np.arange(-half_m, half_m + 0.5 * coarse, coarse), widths)
    at_bound = w >= w_max
    k = int(np.searchsorted(widths, w))
    hi_w = widths[min(k + 1, widths.size - 1)]
    (sse, xc, w, jump), _ = _grid_search(
        x, y, u, np.arange(xc - 2 * coarse, xc + 2 * coarse + 0.5 * bin_m, bin_m),
        np.arange(bin_m, hi_w + 0.5 * bin_m, bin_m))
    fine = bin_m / 10.0
    best, _ = _grid_search(
        x, y, u, np.arange(xc - bin_m, xc + bin_m + 0.5 * fine, fine),
        np.arange(max(w - bin_m, fine), w + bin_m + 0.5 * fine, fine))
    return best, total, at_bound


def fpz_from_jump(x0, y0, ux, diameter_m, *, strip_m, bin_m, threshold=0.5, edge=0.05,
                  loose=6.0, slope=0.0):
    """Width of the localized zone from the jump of ux across mid-height.

    Parameters
    ----------
    x0, y0 : (N,) array_like
        Initial particle centres (m), disc centre at (0, 0).
    ux : (N,) array_like
        Horizontal displacement (m) at the state analysed.
    diameter_m : float
        D (m).
    strip_m, bin_m : float
        Height of the mid-height strip and grid step of the search (m).
    threshold : float
        Least share of the non-uniform variance the jump must explain.
    edge : float
        Fraction of the chord left out at each end.
    loose : float
        A particle is loose, and left out, when its residual exceeds this many robust
        standard deviations and the jump itself.
    slope : float
        Inclination of the zone, dx/dy: the ramp is fitted in ``x - slope y``, so the
        width and the centre are those at mid-height (0: a vertical zone).

    Returns
    -------
    dict
        ``width_m``, ``centre_m``, ``left_m``, ``right_m``, ``jump_m``, ``explained``
        (share of the variance), ``particles`` (in the strip), ``loose`` (left out),
        ``located`` (an opening found: a positive jump explaining at least ``threshold``,
        at any width); NaN width when no jump is found, or when the ramp is as wide as the
        search allows (a smooth field, not a localized zone).
    """
    x0, y0, ux = (np.asarray(a, dtype=float) for a in (x0, y0, ux))
    half = 0.5 * diameter_m * (1.0 - 2.0 * edge)
    sel = (np.abs(y0) < 0.5 * strip_m) & (np.abs(x0) <= half)
    out = {"width_m": math.nan, "centre_m": math.nan, "left_m": math.nan, "right_m": math.nan,
           "jump_m": math.nan, "explained": math.nan, "particles": int(sel.sum()), "loose": 0,
           "located": False}
    if sel.sum() < 8:
        return out
    x, y, u = x0[sel] - slope * y0[sel], y0[sel], ux[sel]
    kept = np.ones(x.size, dtype=bool)
    for _ in range(4):
        (sse, xc, w, jump), total, at_bound = _search(x[kept], y[kept], u[kept], diameter_m,
                                                      half, bin_m)
        _, coef = fit_jump(x[kept], y[kept], u[kept], xc, w)
        resid = u - _design(x, y, xc, w) @ coef
        spread = 1.4826 * float(np.median(np.abs(resid[kept] - np.median(resid[kept]))))
        now = np.abs(resid) <= max(loose * spread, abs(jump))
        if np.array_equal(now, kept) or now.sum() < 8:
            break
        kept = now
    explained = 1.0 - sse / total if total > 0 else 0.0
    located = bool(jump > 0 and explained >= threshold)
    out.update({"explained": float(explained), "jump_m": jump, "centre_m": xc,
                "loose": int((~kept).sum()), "located": located})
    # A ramp as wide as the search allows is a smooth non-uniform field, not a localized zone.
    if located and not at_bound:
        out.update({"width_m": w, "left_m": xc - 0.5 * w, "right_m": xc + 0.5 * w})
    return out


def crack_slope(mid_x, mid_y, *, strip_m, centre_m, half_band_m, min_bonds=5):
    """Inclination dx/dy of the crack in the mid-height strip, from its broken bonds.

    The median line ``x = c + s y`` through the midpoints of the broken bonds in the strip
    within ``half_band_m`` of ``centre_m``: least absolute deviations over slopes every half
    degree up to :data:`CRACK_SLOPE_BOUND_DEG` (``c`` the median of ``x - s y`` for each).

    Parameters
    ----------
    mid_x, mid_y, strip_m
        As :func:`broken_bond_band`.
    centre_m, half_band_m : float
        The bonds taken lie within ``half_band_m`` of ``x = centre_m`` (m).
    min_bonds : int
        Fewer bonds give None.

    Returns
    -------
    float or None
        ``s``; None with fewer than ``min_bonds`` bonds.
    """
    mid_x, mid_y = (np.asarray(a, dtype=float) for a in (mid_x, mid_y))
    sel = (np.abs(mid_y) < 0.5 * strip_m) & (np.abs(mid_x - centre_m) < half_band_m)
    if sel.sum() < min_bonds:
        return None
    x, y = mid_x[sel], mid_y[sel]
    slopes = np.tan(np.radians(np.arange(-CRACK_SLOPE_BOUND_DEG, CRACK_SLOPE_BOUND_DEG + 0.25,
                                         0.5)))
    sheared = x[None, :] - slopes[:, None] * y[None, :]
    cost = np.abs(sheared - np.median(sheared, axis=1, keepdims=True)).sum(axis=1)
    return float(slopes[int(np.argmin(cost))])


def zone_fit(x0, y0, ux, diameter_m, *, bond_mid_x, bond_mid_y, strip_m, bin_m,
             threshold=0.5):
    """The localized zone, vertical or along the crack.

    :func:`fpz_from_jump` with a vertical zone; then the inclination of the broken bonds
    in the strip within D/4 of that zone's centre (:func:`crack_slope`) and the zone along
    it, kept where it explains more than the vertical one.

    Parameters
    ----------
    x0, y0, ux, diameter_m, strip_m, bin_m, threshold
        As :func:`fpz_from_jump`.
    bond_mid_x, bond_mid_y : (B,) array_like or None
        Initial midpoints of the bonds broken at this state (m); None: vertical only.

    Returns
    -------
    dict
        :func:`fpz_from_jump`'s, with ``inclination_deg`` of the zone kept (0: vertical) and
        ``bonds_inclination_deg`` of the bonds (None without them or with fewer than five).
    """
    def fit(slope):
        return fpz_from_jump(x0, y0, ux, diameter_m, strip_m=strip_m, bin_m=bin_m,
                             threshold=threshold, slope=slope)

    best, slope = fit(0.0), None
    if bond_mid_x is not None:
        centre = best["centre_m"] if math.isfinite(best["centre_m"]) else 0.0
        slope = crack_slope(bond_mid_x, bond_mid_y, strip_m=strip_m, centre_m=centre,
                            half_band_m=0.25 * diameter_m)
    bonds_deg = None if slope is None else math.degrees(math.atan(slope))
    inclination = 0.0
    if slope:
        inclined = fit(slope)
        if inclined["explained"] > best["explained"]:
            best, inclination = inclined, bonds_deg
    return {**best, "inclination_deg": inclination, "bonds_inclination_deg": bonds_deg}


def crack_displacements(x0, y0, ux, uy, *, centre_m, width_m, strip_m, slope=0.0):
    """Crack opening and sliding at mid-height across a known zone (inclined by ``slope``,
    dx/dy, as in :func:`fpz_from_jump`).

    Returns
    -------
    dict
        ``normal_m`` (jump of ux), ``tangential_m`` (jump of uy) across the zone;
        NaN when the strip holds fewer than 8 particles.
    """
    x0, y0, ux, uy = (np.asarray(a, dtype=float) for a in (x0, y0, ux, uy))
    sel = np.abs(y0) < 0.5 * strip_m
    if sel.sum() < 8 or not math.isfinite(width_m):
        return {"normal_m": math.nan, "tangential_m": math.nan}
    x = x0[sel] - slope * y0[sel]
    normal, _ = fit_jump(x, y0[sel], ux[sel], centre_m, width_m)
    tangential, _ = fit_jump(x, y0[sel], uy[sel], centre_m, width_m)
    return {"normal_m": normal, "tangential_m": tangential}


def broken_bond_band(mid_x, mid_y, *, strip_m, q=0.05, min_bonds=5):
    """Width of the band holding the broken bonds at mid-height.

    Parameters
    ----------
    mid_x, mid_y : (B,) array_like
        Initial midpoints of the broken bonds (m).
    strip_m : float
        Height of the mid-height strip (m).
    q : float
        Quantile (the width is the q to 1-q spread divided by 1 - 2q).
    min_bonds : int
        Fewer broken bonds in the strip give NaN.

    Returns
    -------
    dict
        ``width_m``, ``centre_m``, ``bonds`` (in the strip).
    """
    mid_x = np.asarray(mid_x, dtype=float)
    sel = np.abs(np.asarray(mid_y, dtype=float)) < 0.5 * strip_m
    n = int(sel.sum())
    if n < min_bonds:
        return {"width_m": math.nan, "centre_m": math.nan, "bonds": n}
    lo, hi = np.quantile(mid_x[sel], [q, 1.0 - q])
    return {"width_m": float((hi - lo) / (1.0 - 2.0 * q)), "centre_m": float(np.median(mid_x[sel])),
            "bonds": n}
