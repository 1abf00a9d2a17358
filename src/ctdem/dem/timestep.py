"""Critical time step from a global-stiffness estimate (physics-spec 6 and 8.10).

Every interaction of the list (real contacts, bonds included whatever their force,
and candidates within the skin, which may become contacts before the next
estimate) adds to both particles a translational diagonal stiffness
``ks + (kn - ks) n_k^2`` and a rotational one ``ks r^2`` (plus ``kr = ra rb ks alpha_r``,
alpha_r = 2, when ``include_kr``, as YADE's GlobalStiffnessTimeStepper does).  Unlike
YADE, zero-force contacts are not skipped, so a stress-free bonded packing gets its
real stiffness and never a P-wave guess.  Per body
``dt_b = sqrt(2) sqrt(min(m / max_k K_k, I / K_rot))`` (YADE uses 1.41044): for two equal
spheres on one spring this is exactly the leapfrog stability limit ``2 / omega``.
Clusters sum their members' stiffnesses and add ``K_tr |rho|^2`` to the rotational one
(YADE leaves that parallel-axis term out, which can only overestimate the step).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ctdem.codes import KIND_FREE
from ctdem.errors import InputError

__all__ = ["critical_dt", "check_dt"]


@njit(cache=True)
def _stiffness(n, ci, cj, kn, ks, x, y, r, include_kr):  # pragma: no cover
    kx = np.zeros(n)
    ky = np.zeros(n)
    kr = np.zeros(n)
    for k in range(ci.shape[0]):
        i = ci[k]
        j = cj[k]
        dx = x[j] - x[i]
        dy = y[j] - y[i]
        d = np.sqrt(dx * dx + dy * dy)
        if d == 0.0:
            continue
        nx = dx / d
        ny = dy / d
        a = ks[k] + (kn[k] - ks[k]) * nx * nx
        b = ks[k] + (kn[k] - ks[k]) * ny * ny
        extra = 2.0 * r[i] * r[j] * ks[k] if include_kr else 0.0
        kx[i] += a
        ky[i] += b
        kx[j] += a
        ky[j] += b
        kr[i] += ks[k] * r[i] * r[i] + extra
        kr[j] += ks[k] * r[j] * r[j] + extra
    return kx, ky, kr


def critical_dt(scene, inter, x, y, cl_x=None, cl_y=None, include_kr=True) -> float:
    """The critical (stability-limit) time step of the scene, without safety factor.

    Parameters
    ----------
    scene : Scene
    inter : dict
        Interaction arrays (``i, j, kn, ks``).
    x, y : (N,) ndarray
        Current positions.
    cl_x, cl_y : (C,) ndarray, optional
        Current cluster centroids (default: the scene's).
    include_kr : bool
        Add YADE's ``kr`` rotational term.

    Returns
    -------
    float
        Seconds; ``inf`` if no particle has a contact.
    """
    kx, ky, kr = _stiffness(scene.n, inter["i"], inter["j"], inter["kn"], inter["ks"], x, y,
                            scene.r, bool(include_kr))
    free = scene.kind == KIND_FREE
    best = math.inf
    ktr = np.maximum(kx, ky)
    if np.any(free):
        with np.errstate(divide="ignore"):
            t = np.minimum(scene.m[free] / ktr[free], scene.inertia[free] / kr[free])
        best = min(best, float(np.min(t)))
    if scene.n_clusters:
        cl_x = scene.cl_x if cl_x is None else cl_x
        cl_y = scene.cl_y if cl_y is None else cl_y
        sel = scene.cluster >= 0
        c = scene.cluster[sel]
        nc = scene.n_clusters
        ckx = np.bincount(c, weights=kx[sel], minlength=nc)
        cky = np.bincount(c, weights=ky[sel], minlength=nc)
        rho2 = (x[sel] - cl_x[c]) ** 2 + (y[sel] - cl_y[c]) ** 2
        ckr = np.bincount(c, weights=kr[sel] + ktr[sel] * rho2, minlength=nc)
        with np.errstate(divide="ignore"):
            t = np.minimum(scene.cl_m / np.maximum(ckx, cky), scene.cl_inertia / ckr)
        best = min(best, float(np.min(t)))
    return math.sqrt(2.0) * math.sqrt(best) if math.isfinite(best) else math.inf


def check_dt(dt: float, dt_crit: float, where="dem.dt_s") -> None:
    """Refuse a time step above the critical one.

    Raises
    ------
    InputError
        If ``dt > dt_crit``.
    """
    if not dt > 0 or not math.isfinite(dt):
        raise InputError(None, where, f"time step {dt!r} is not a positive number",
                         "give dt_s > 0 or leave it null for the automatic estimate")
    if dt > dt_crit:
        raise InputError(None, where,
                         f"time step {dt:.4g} s is above the critical step {dt_crit:.4g} s",
                         f"use dt_s <= {dt_crit:.4g} (or null: safety x critical)")
