"""Macroscopic constants from a virtual test's series, each with how it was measured.

- Strength: the peak of ``stress_Pa`` (mean platen force over ``width L``) and the row it
  was reached at.
- E: the least-squares slope (with intercept) of ``stress_Pa`` against the gauge's
  ``strain_axial`` over the rows before the peak whose stress lies between ``window[0]`` and
  ``window[1]`` times the peak: the strain window reported is the strain range of those rows.
- nu: the least-squares slope of ``strain_lateral`` against ``strain_axial`` over the same
  rows.
- ``E_platen_Pa``: the same fit against the platens' strain (clamped ends and platen
  contacts included: an apparent modulus, for comparison).
"""

from __future__ import annotations

import numpy as np

from ctdem.errors import InputError

__all__ = ["measure", "ELASTIC_WINDOW"]

#: the elastic stage: rows between 10 % and 50 % of the peak stress (before the peak)
ELASTIC_WINDOW = (0.1, 0.5)

#: fewest rows in the elastic window
MIN_ROWS = 5


def _slope(x, y):
    return float(np.polyfit(x, y, 1)[0])


def measure(test: dict, window=ELASTIC_WINDOW) -> dict:
    """E, nu and the strength of one virtual test.

    Parameters
    ----------
    test : dict
        From :func:`ctdem.calibrate.virtual.uniaxial`.
    window : (float, float)
        Elastic stage as shares of the peak stress.

    Returns
    -------
    dict
        ``mode``, ``E_Pa``, ``nu``, ``E_platen_Pa``, ``strength_Pa``, ``peak_strain``
        (gauge), ``peak_step``, ``peak_reached`` (bonds broke and the stress fell after the
        peak; else the strength is only the largest stress seen), ``window``:
        ``{"stress_share": window, "strain_axial": [lo, hi], "rows": n}``, ``stop_reason``.

    Raises
    ------
    InputError
        Fewer than :data:`MIN_ROWS` rows in the window (record more often).
    """
    s = test["series"]
    stress = s["stress_Pa"]
    k = int(np.argmax(stress))
    peak = float(stress[k])
    pre = np.arange(stress.size) <= k
    sel = pre & (stress >= window[0] * peak) & (stress <= window[1] * peak)
    if np.count_nonzero(sel) < MIN_ROWS:
        raise InputError(None, "record_every", f"{np.count_nonzero(sel)} rows in the elastic "
                         f"window of the {test['mode']} test", "record more often")
    eps = s["strain_axial"][sel]
    return {
        "mode": test["mode"],
        "E_Pa": _slope(eps, stress[sel]),
        "nu": _slope(eps, s["strain_lateral"][sel]),
        "E_platen_Pa": _slope(s["strain_platen"][sel], stress[sel]),
        "strength_Pa": peak,
        "peak_strain": float(s["strain_axial"][k]),
        "peak_step": int(s["step"][k]),
        "peak_reached": bool(s["broken_bonds"][-1] > 0 and stress[-1] < peak),
        "window": {"stress_share": list(window), "strain_axial": [float(eps.min()),
                                                                  float(eps.max())],
                   "rows": int(np.count_nonzero(sel))},
        "stop_reason": test["stop_reason"],
    }
