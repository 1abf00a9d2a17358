"""Energy ledger: shares of the external work, absorbed vs released, balance residual.

Terms (``/series/energy*/<term>``, J): external work ``W``; internal terms
``elastic_normal, elastic_shear, friction, kinetic, damping, removed_tensile,
removed_shear`` and ``untracked`` (non-zero only in the solver's YADE-compatible mode);
``residual = W - sum(internal)``.  Shares are fractions of W at the
state (the paper's "normalized" energies are fractions of the total).  The internal
energy of the fractured band is the energy *absorbed*, that of the rest of the
specimen the energy *released* (paper Sect. 6.4).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["INTERNAL_TERMS", "internal_total", "shares_at", "absorbed_released",
           "split_mismatch", "residual_stats"]

INTERNAL_TERMS = ("elastic_normal", "elastic_shear", "friction", "kinetic", "damping",
                  "removed_tensile", "removed_shear", "untracked")


def internal_total(ledger: dict) -> np.ndarray:
    """Sum of the internal terms present in ``ledger`` (J, per sample)."""
    terms = [np.asarray(ledger[k], dtype=float) for k in INTERNAL_TERMS if k in ledger]
    return np.sum(terms, axis=0) if terms else np.array([])


def shares_at(ledger: dict, index: int) -> dict:
    """Fractions of the external work W held by each term at sample ``index``.

    Returns
    -------
    dict
        One share per term present, plus ``elastic`` (normal + shear) and ``removed``
        (tensile + shear); NaN everywhere when W is missing or not positive.
    """
    if "W" not in ledger:
        return {}
    work = float(ledger["W"][index])
    out = {}
    for key in (*INTERNAL_TERMS, "residual"):
        if key in ledger:
            out[key] = float(ledger[key][index]) / work if work > 0 else math.nan
    for name, parts in (("elastic", ("elastic_normal", "elastic_shear")),
                        ("removed", ("removed_tensile", "removed_shear"))):
        present = [out[p] for p in parts if p in out]
        if present:
            out[name] = float(sum(present))
    return out


def absorbed_released(band: dict, rest: dict, index: int) -> dict:
    """Internal energy absorbed in the band and released in the rest at ``index``.

    Returns
    -------
    dict
        ``absorbed_J``, ``released_J`` and ``ratio`` (absorbed / released); NaN when
        the split is not in the file.
    """
    if not band or not rest:
        return {"absorbed_J": math.nan, "released_J": math.nan, "ratio": math.nan}
    absorbed = float(internal_total(band)[index])
    released = float(internal_total(rest)[index])
    ratio = absorbed / released if released > 0 else math.nan
    return {"absorbed_J": absorbed, "released_J": released, "ratio": ratio}


def split_mismatch(whole: dict, band: dict, rest: dict) -> float:
    """Largest |band + rest - whole| over terms and samples, relative to max |W|.

    A check that the regional split sums to the whole-specimen ledger; NaN when the
    split is absent.
    """
    if not whole or not band or not rest or "W" not in whole:
        return math.nan
    scale = float(np.abs(whole["W"]).max()) or 1.0
    worst = 0.0
    for key in INTERNAL_TERMS:
        if key in whole and key in band and key in rest:
            worst = max(worst, float(np.abs(band[key] + rest[key] - whole[key]).max()))
    return worst / scale


def residual_stats(ledger: dict, index_peak: int) -> dict:
    """Balance residual relative to W: at the peak, at the end, and the largest.

    The largest is taken over samples where W exceeds 1 % of its final value, so the
    first steps (W near 0) do not dominate.
    """
    if "W" not in ledger:
        return {"peak": math.nan, "end": math.nan, "max": math.nan}
    work = np.asarray(ledger["W"], dtype=float)
    resid = np.asarray(ledger["residual"], dtype=float) if "residual" in ledger \
        else work - internal_total(ledger)
    scale = max(float(np.abs(work).max()), 1e-300)
    live = np.abs(work) > 0.01 * scale
    rel = np.where(live, resid / np.where(live, work, 1.0), 0.0)
    peak = float(resid[index_peak] / work[index_peak]) if work[index_peak] else math.nan
    end = float(resid[-1] / work[-1]) if work[-1] else math.nan
    return {"peak": peak, "end": end, "max": float(np.abs(rel).max())}
