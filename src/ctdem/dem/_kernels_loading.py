"""The loading-control kernels: the top body's downward speed for a step.

A control is an entry of :data:`ctdem.dem.controls.CONTROLS` and a branch of
:func:`top_velocity`, chosen by its kernel id (``prm[2]``; the ids are defined here).
Compiled into the step loop (``_kernels_step``) like the law and integration kernels.
"""

from numba import njit

__all__ = ["CONTROL_VELOCITY", "CONTROL_CMOD", "top_velocity"]

#: kernel ids of the controls (``SimState.prm[PRM["control"]]``)
CONTROL_VELOCITY = 0
CONTROL_CMOD = 1


@njit(cache=True, error_model="numpy")
def top_velocity(sc, prm, x, cmod_left, cmod_right, dt):  # pragma: no cover
    """The loading control: the top body's downward speed for this step.

    Stores the gauge's CMOD in ``sc[19]`` and the speed in ``sc[2]``; CMOD control
    (``prm[2] == CONTROL_CMOD``) is a proportional servo on CMOD(t) = rate t, clipped to
    +-``prm[6]``; velocity control moves the top at ``prm[3]``.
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
        cmod = sr / nr - sl / nl - prm[10]
    sc[19] = cmod
    if int(prm[2]) == CONTROL_CMOD:
        v = prm[5] * (prm[4] * (sc[0] + dt) - cmod)
        if v > prm[6]:
            v = prm[6]
        elif v < -prm[6]:
            v = -prm[6]
    else:
        v = prm[3]
    sc[2] = v
    return v
