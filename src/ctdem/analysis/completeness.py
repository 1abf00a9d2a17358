"""Whether a run is complete: it passed its peak and ended by the stop criterion.

A run is *complete* only when the solver ended it by one of its stop criteria past the
peak: bonds broke, the crack opened and P stayed below ``dem.stop_fraction`` of P_max (the
root attribute ``stop_reason`` of ``sim.h5`` then reads ``"P below 0.30 P_max after the
peak"``), or the crack is open through, CMOD grown by ``dem.stop_cmod_over_d`` D since the
peak once P has also fallen below 0.8 P_max after it or climbed back to
:data:`STOP_CLIMB_BACK` P_max, else :data:`STOP_CMOD_CAP` times that growth (``"CMOD past 1
per mille of D after the peak"``); see
:func:`ctdem.dem.driver.stop_reason`.  A run ended by ``dem.max_steps``,
``dem.max_displacement_mm`` or ``dem.max_cmod_mm`` is incomplete even if P fell a little:
its peak may not have been reached, so its sigma_max is a lower bound.  A file without the
attribute (older or hand-made) is judged from its series: complete when P fell below
:data:`SERIES_FALL_FRACTION` of P_max after the peak.
"""

from __future__ import annotations

import numpy as np

__all__ = ["STOP_CRITERION_PREFIX", "STOP_CRACK_OPEN_PREFIX", "STOP_CMOD_CAP",
           "STOP_CLIMB_BACK", "SERIES_FALL_FRACTION", "UNKNOWN", "completeness",
           "incomplete_message"]

#: How the stop criterion's ``stop_reason`` begins (the rest names ``dem.stop_fraction``).
STOP_CRITERION_PREFIX = "P below"

#: How the crack-open criterion's ``stop_reason`` begins (the rest names
#: ``dem.stop_cmod_over_d``).
STOP_CRACK_OPEN_PREFIX = "CMOD past"

#: The crack-open criterion waits for P to fall below 0.8 P_max after the peak (the
#: ``post80`` state the FPZ width is read at), up to this many times ``dem.stop_cmod_over_d``
#: D of CMOD growth (split halves that bear on wide strips again may hold P up).
STOP_CMOD_CAP = 3.0

#: While it waits, P back at this share of P_max ends the test: the split halves bear on the
#: loaders again, and going on would let their load pass the split's peak and stand as P_max.
STOP_CLIMB_BACK = 0.95

#: Without a ``stop_reason``: the share of P_max that P must fall below after the peak.
SERIES_FALL_FRACTION = 0.5

#: The ``stop_reason`` of a file that has none.
UNKNOWN = "unknown"

#: What to raise for each limit that can end a run early.
_LIMIT_HINTS = {"max_steps": "raise dem.max_steps",
                "displacement limit": "raise dem.max_displacement_mm",
                "CMOD limit": "raise dem.max_cmod_mm"}


def completeness(stop_reason, P) -> dict:
    """Whether a run passed its peak and ended by the stop criterion.

    Parameters
    ----------
    stop_reason : str or None
        The root attribute ``stop_reason`` of ``sim.h5``; None or empty when absent.
    P : array_like
        The force series, N (used only when ``stop_reason`` is absent).

    Returns
    -------
    dict
        ``stop_reason`` (``"unknown"`` when absent), ``complete`` (bool) and
        ``complete_from`` (``"stop_reason"``, or ``"series"`` when inferred from P).

    Examples
    --------
    >>> completeness("max_steps", [0.0, 1.0, 0.1])["complete"]
    False
    >>> completeness(None, [0.0, 1.0, 0.4])
    {'stop_reason': 'unknown', 'complete': True, 'complete_from': 'series'}
    """
    if stop_reason:
        return {"stop_reason": str(stop_reason),
                "complete": str(stop_reason).startswith((STOP_CRITERION_PREFIX,
                                                         STOP_CRACK_OPEN_PREFIX)),
                "complete_from": "stop_reason"}
    force = np.asarray(P, dtype=float)
    peak = int(np.argmax(force)) if force.size else 0
    after = force[peak + 1:]
    fell = bool(force.size and force[peak] > 0 and after.size
                and after.min() < SERIES_FALL_FRACTION * force[peak])
    return {"stop_reason": UNKNOWN, "complete": fell, "complete_from": "series"}


def incomplete_message(where, verdict: dict) -> str:
    """The warning for an incomplete run (``verdict`` from :func:`completeness`)."""
    reason = verdict["stop_reason"]
    if reason == UNKNOWN:
        cause = (f"has no stop_reason and its P does not fall below {SERIES_FALL_FRACTION:g} "
                 "P_max after its peak")
        hint = "rerun it with ctdem simulate"
    else:
        cause = f"stopped by {reason} before the stop criterion"
        hint = _LIMIT_HINTS.get(reason, "rerun it with a longer test")
    return (f"{where}: {cause}: its sigma_max is a lower bound and its post-peak metrics are "
            f"partial; the report marks it and leaves it out of the size-effect fit ({hint})")
