"""What a growing energy residual points to, read from the ledger rows the run recorded.

The run stops when ``|W - sum of energies|`` exceeds ``dem.residual_limit`` of W
(:func:`ctdem.dem.driver`'s energy check).  The residual has a few known sources, each with
its own remedy, and each leaves a mark on the ledger over the rows before the stop:

- **the loaders lost the specimen**: P has been 0 over the last rows after it was carried
  (a rough disc's pole knocked away at the first contact, the disc squeezed out sideways or
  bouncing: the paper's random D74 disc at 0.05 m/s moved off at 0.17 m/s), and the ledger of
  the fast free motion drifts; the test failed: seat the loaders or start slower;
- **not quasi-static**: kinetic energy a large share of W; the loading is too fast for the
  disc (a finer time step does not help): lower the rate or raise the damping;
- **chattering contacts**: contacts that open and close book their stored energy as
  friction at each opening (a stiff loader on the sphere under it; tests/dem/test_stability.py
  measures this), so the residual moves opposite to the friction term: a softer loading
  contact (``material.loading_stiffness_factor``) or a smaller step;
- **bond breaks**: the residual grows in the rows where many bonds break (energy released
  faster than a step resolves): a smaller step;
- otherwise the integration itself: a smaller step.

:func:`residual_advice` names the source the rows show, with its numbers, as the fix of the
run's one-line error.
"""

from __future__ import annotations

import numpy as np

__all__ = ["residual_advice", "KINETIC_SHARE", "TRACKING", "WINDOW_ROWS", "LOST_ROWS"]

#: kinetic energy above this share of W: the loading is too fast for a quasi-static test
KINETIC_SHARE = 0.05
#: a term "explains" the residual's change when it undoes it to within this fraction
TRACKING = 0.3
#: rows before the stop over which the changes are read
WINDOW_ROWS = 20
#: P zero over this many rows before the stop, after it was carried: the loaders lost the disc
LOST_ROWS = 5


def residual_advice(energy: dict, broken_bonds, *, rate_key: str, P=None) -> str:
    """The likely source of a residual that grew too large, and what to change.

    Parameters
    ----------
    energy : dict of str to sequence of float
        The whole-specimen ledger rows (J): ``W``, ``kinetic``, ``friction``, ``residual``.
    broken_bonds : sequence of int
        Broken bonds at each row.
    rate_key : str
        The config key of the loading rate (``dem.velocity_m_s`` or ``dem.cmod_rate_m_s``).
    P : sequence of float, optional
        The force on the top loading body at each row (N).

    Returns
    -------
    str
        One sentence: what the rows show and the setting to change.

    Examples
    --------
    >>> rows = {"W": [0, 1, 2], "kinetic": [0, 0.3, 0.6], "friction": [0, 0, 0],
    ...         "residual": [0, 0.1, 0.3]}
    >>> residual_advice(rows, [0, 0, 0], rate_key="velocity_m_s")
    'the kinetic energy is 30% of W: the loading is too fast; lower dem.velocity_m_s or raise dem.damping'
    """
    w = np.asarray(energy["W"], float)
    residual = np.asarray(energy["residual"], float)
    friction = np.asarray(energy["friction"], float)
    kinetic = np.asarray(energy["kinetic"], float)
    broken = np.asarray(broken_bonds, float)
    start = max(0, w.size - 1 - WINDOW_ROWS)
    if P is not None and w.size > LOST_ROWS and np.max(P) > 0 and not np.any(P[-LOST_ROWS:]):
        return (f"P has been 0 for the last {LOST_ROWS} rows after carrying up to "
                f"{np.max(P):.3g} N (kinetic energy {kinetic[-1] / w[-1]:.0%} of W): the loaders "
                "lost the specimen (knocked away or squeezed out at the first contact); the test "
                f"failed: seat the loaders (a smoother pole) or start slower (dem.{rate_key})")
    if w[-1] > 0 and kinetic[-1] > KINETIC_SHARE * w[-1]:
        return (f"the kinetic energy is {kinetic[-1] / w[-1]:.0%} of W: the loading is too "
                f"fast; lower dem.{rate_key} or raise dem.damping")
    d_res = residual[-1] - residual[start]
    d_fric = friction[-1] - friction[start]
    if d_fric != 0 and abs(d_res + d_fric) < TRACKING * abs(d_res):
        return (f"the residual moved by {d_res:.3g} J as friction moved by {d_fric:.3g} J "
                "(contacts opening and closing, e.g. a stiff loader chattering): lower "
                "material.loading_stiffness_factor or dem.dt_safety")
    breaks = broken[-1] - broken[start]
    if breaks > 0 and broken[-1] > 0 and breaks >= 0.5 * broken[-1]:
        return (f"{breaks:.0f} of {broken[-1]:.0f} broken bonds broke in the last "
                f"{w.size - 1 - start} rows: lower dem.dt_safety")
    return "lower dem.dt_safety"
