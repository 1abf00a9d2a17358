"""Bonds and contacts: broken bonds by kind and mode, coordination, strong force shares.

* Bond kinds (``/bonds/kind``): 0 matrix (matrix-matrix), 1 ITZ (aggregate-matrix).
  Modes (``/bonds/break_mode``): 1 tension, 2 shear.  A bond broken "before the
  peak" has ``0 <= break_step <= step of the peak``.
* Strong forces (paper Sect. 7.3): of the compressive normal forces (fn > 0) the
  share above ``fraction`` times the largest compressive one; likewise for the tensile
  ones (fn < 0).  Contacts with a loading body (phase 3) are left out.  The paper's
  Fig. 12 caption colours forces "above the mean value" instead: that share is given too
  (``above_mean_*_share``); the two differ a lot when one contact under a loader carries
  the largest force.  The largest compressive force with the loaders' contacts counted too
  (``max_compressive_with_loaders_N``) is given beside it: a code that keeps its loading
  bodies as particles of the scene (YADE's loading spheres) counts them in its statistics
  of every interaction, and on a rod-loaded disc the largest force at the peak is the rod's.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["KINDS", "MODES", "broken_counts", "strong_forces", "strong_compressive",
           "series_at"]

KINDS = {0: "matrix", 1: "itz"}
MODES = {1: "tension", 2: "shear"}


def broken_counts(kind, break_step, break_mode, step_peak) -> dict:
    """Broken bonds by kind and mode, up to the peak and up to the end.

    Returns
    -------
    dict
        ``{"<kind>_<mode>_<peak|end|after>": int}`` for every kind and mode (``after``:
        broken after the peak), plus ``total_peak``, ``total_end`` and ``total_after``.
    """
    kind = np.asarray(kind)
    step = np.asarray(break_step)
    mode = np.asarray(break_mode)
    broken = step >= 0
    out = {}
    for when, mask in (("peak", broken & (step <= step_peak)), ("end", broken)):
        for k, kname in KINDS.items():
            for m, mname in MODES.items():
                out[f"{kname}_{mname}_{when}"] = int(np.sum(mask & (kind == k) & (mode == m)))
        out[f"total_{when}"] = int(mask.sum())
    for key in [k for k in out if k.endswith("_end")]:
        out[key[:-4] + "_after"] = out[key] - out[key[:-4] + "_peak"]
    return out


def strong_forces(fn, i, j, phase, *, fraction=0.5) -> dict:
    """Shares of strong compressive and tensile normal forces, and the largest ones.

    Parameters
    ----------
    fn : (C,) array_like
        Signed normal force per contact (N, compression > 0).
    i, j : (C,) array_like of int
        Particle ids of each contact.
    phase : (N,) array_like
        Particle phases; contacts touching phase 3 (loading bodies) are ignored.
    fraction : float
        Threshold of a strong force as a fraction of the largest of its sign.

    Returns
    -------
    dict
        ``strong_compressive_share``, ``strong_tensile_share`` (0..1),
        ``above_mean_compressive_share``, ``above_mean_tensile_share`` (0..1),
        ``max_compressive_N``, ``max_tensile_N``, ``mean_compressive_N``,
        ``mean_tensile_N`` (>= 0), ``contacts``; ``max_compressive_with_loaders_N``, the
        largest compressive force of every contact, the loading bodies' too (0 without one).
    """
    fn = np.asarray(fn, dtype=float)
    phase = np.asarray(phase)
    keep = (phase[np.asarray(i)] != 3) & (phase[np.asarray(j)] != 3)
    with_loaders = float(fn.max(initial=0.0))
    fn = fn[keep]
    out = {"contacts": int(fn.size), "max_compressive_with_loaders_N": with_loaders}
    for name, values in (("compressive", fn[fn > 0]), ("tensile", -fn[fn < 0])):
        if values.size:
            top = float(values.max())
            out[f"strong_{name}_share"] = float(np.mean(values > fraction * top))
            out[f"above_mean_{name}_share"] = float(np.mean(values > values.mean()))
            out[f"max_{name}_N"] = top
            out[f"mean_{name}_N"] = float(values.mean())
        else:
            out[f"strong_{name}_share"] = out[f"above_mean_{name}_share"] = math.nan
            out[f"max_{name}_N"] = out[f"mean_{name}_N"] = 0.0
    return out


def strong_compressive(fn, i, j, phase, *, fraction=0.5) -> tuple[np.ndarray, float]:
    """The strong compressive contacts of :func:`strong_forces`: the force chains.

    Parameters
    ----------
    fn, i, j, phase, fraction
        As for :func:`strong_forces`.

    Returns
    -------
    strong : (C,) ndarray of bool
        Contacts of the specimen (no loading body) with ``fn > fraction`` times the largest
        compressive force among them; ``strong.sum()`` divided by the number of those in
        compression is ``strong_compressive_share``.
    threshold_N : float
        That force (NaN when no specimen contact is in compression).
    """
    fn = np.asarray(fn, dtype=float)
    phase = np.asarray(phase)
    compressive = (fn > 0) & (phase[np.asarray(i)] != 3) & (phase[np.asarray(j)] != 3)
    if not compressive.any():
        return np.zeros(fn.size, dtype=bool), math.nan
    threshold = fraction * float(fn[compressive].max())
    return compressive & (fn > threshold), threshold


def series_at(values, index) -> float:
    """``values[index]`` as a float (NaN for an empty series)."""
    values = np.asarray(values, dtype=float)
    return float(values[index]) if values.size else math.nan
