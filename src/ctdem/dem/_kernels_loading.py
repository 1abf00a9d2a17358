"""The loading-control kernels: the top body's downward speed for a step.

A control is an entry of :data:`ctdem.dem.controls.CONTROLS` and a branch of
:func:`top_velocity`, chosen by its kernel id (``prm[PRM_CONTROL]``; the ids are defined here).
Compiled into the step loop (``_kernels_step``) like the law and integration kernels.
"""

from numba import njit

from ctdem.dem.layout import (
    PRM_CMOD0,
    PRM_CMOD_GAIN,
    PRM_CMOD_RATE,
    PRM_CONTROL,
    PRM_V_MAX,
    PRM_VELOCITY,
    SC_CMOD,
    SC_T,
    SC_V_TOP,
)

__all__ = ["CONTROL_VELOCITY", "CONTROL_CMOD", "top_velocity"]

#: kernel ids of the controls (``SimState.prm[PRM_CONTROL]``)
CONTROL_VELOCITY = 0
CONTROL_CMOD = 1


@njit(cache=True, error_model="numpy")
def top_velocity(sc, prm, x, cmod_left, cmod_right, dt):  # pragma: no cover
    """The loading control: the top body's downward speed for this step.

    Stores the gauge's CMOD in ``sc[SC_CMOD]`` and the speed in ``sc[SC_V_TOP]``; CMOD control
    (``prm[PRM_CONTROL] == CONTROL_CMOD``) is a proportional servo on CMOD(t) = rate t,
    clipped to +-``prm[PRM_V_MAX]``; velocity control moves the top at ``prm[PRM_VELOCITY]``.
    """
    nl = cmod_left.shape[0]
    nr = cmod_right.shape[0]
    cmod = 0.0
    if nl > 0 and nr > 0:
        sl = 0.0
        for e in range(nl):
            sl += x[cmod_left[e]]
        sr = 0.0
        for e in range(nr):
            sr += x[cmod_right[e]]
        cmod = sr / nr - sl / nl - prm[PRM_CMOD0]
    sc[SC_CMOD] = cmod
    if int(prm[PRM_CONTROL]) == CONTROL_CMOD:
        v = prm[PRM_CMOD_GAIN] * (prm[PRM_CMOD_RATE] * (sc[SC_T] + dt) - cmod)
        if v > prm[PRM_V_MAX]:
            v = prm[PRM_V_MAX]
        elif v < -prm[PRM_V_MAX]:
            v = -prm[PRM_V_MAX]
    else:
        v = prm[PRM_VELOCITY]
    sc[SC_V_TOP] = v
    return v
