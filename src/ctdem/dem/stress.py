"""Average stress from contact forces (Love-Weber), for checks against elasticity.

``sigma_ab = -(1 / (A L)) sum_c w_c F_a l_b`` over contacts ``c`` with at least one sphere
centre in a circle of area ``A``: ``F`` is the force on sphere j, ``l = x_j - x_i`` the branch
vector, ``w_c`` 1 when both centres are inside and 1/2 when one is; tension positive.
"""

from __future__ import annotations

import numpy as np

__all__ = ["love_weber"]


def love_weber(state, centre=(0.0, 0.0), radius=1e-3, thickness=None) -> np.ndarray:
    """The (2, 2) average stress tensor (Pa, tension positive) in a circle.

    Parameters
    ----------
    state : SimState
    centre : (float, float)
        Centre of the averaging circle (m).
    radius : float
        Its radius (m).
    thickness : float, optional
        Out-of-plane length L (default the scene's).
    """
    thickness = state.scene.thickness_m if thickness is None else thickness
    it = state.inter
    real = it["state"] == 1
    i, j = it["i"][real], it["j"][real]
    x, y = state.p["x"], state.p["y"]
    lx = x[j] - x[i]
    ly = y[j] - y[i]
    d = np.hypot(lx, ly)
    nx, ny = lx / d, ly / d
    fx = it["fn"][real] * nx + it["fsx"][real]
    fy = it["fn"][real] * ny + it["fsy"][real]
    inside = np.hypot(x - centre[0], y - centre[1]) < radius
    w = 0.5 * (inside[i].astype(float) + inside[j].astype(float))
    area = np.pi * radius ** 2
    s = np.empty((2, 2))
    s[0, 0] = np.sum(w * fx * lx)
    s[0, 1] = np.sum(w * fx * ly)
    s[1, 0] = np.sum(w * fy * lx)
    s[1, 1] = np.sum(w * fy * ly)
    return -s / (area * thickness)
