"""Numba kernels of the motion integration (physics-spec.md section 4, 8.8).

Per particle, from the forces and torques the law summed (:mod:`ctdem.dem._kernels_law`),
the leapfrog of YADE's NewtonIntegrator with local damping
``a <- a (1 - lambda sgn(a (v + dt/2 a)))``, ``sgn(0) = 0``, on x, y and theta, one block of
particles at a time (:func:`integrate_block`: the step calls it for a block as soon as the
law has summed the block's forces, in the same thread).  Particle kinds
(:mod:`ctdem.codes`): ``KIND_FREE``, ``KIND_MEMBER`` (forces summed only; the cluster kernel
moves it), ``KIND_TOP`` and ``KIND_BOTTOM``, the loading bodies (prescribed velocity).

Accumulator columns (``acc[block, col]``, :mod:`ctdem.dem.layout`): damping dissipation
and kinetic energy (band/rest), external work, P (force of the specimen on the top body,
+y), the largest squared displacement since the last neighbour-list build, the force of
the specimen on the bottom body (-y).
"""

import numpy as np
from numba import njit

from ctdem.codes import KIND_BOTTOM, KIND_FREE, KIND_TOP
from ctdem.dem.layout import (
    ACC_DAMPING_BAND,
    ACC_DAMPING_REST,
    ACC_KINETIC_BAND,
    ACC_KINETIC_REST,
    ACC_MAX_DISP2,
    ACC_P_BOTTOM,
    ACC_P_TOP,
    ACC_WORK,
    CL_DAMPING_BAND,
    CL_KINETIC_BAND,
)

__all__ = ["integrate_block", "integrate_clusters"]


@njit(cache=True, error_model="numpy", inline="always")
def _sgn(v):
    """``sgn(v)`` with ``sgn(0) = sgn(nan) = 0``, computed from the comparisons without a branch.

    The sign of ``a (v + dt/2 a)`` changes at random from particle to particle, so a
    branch mispredicts about half the time: the branchless form halves the integration's
    cost (same values).
    """
    return (v > 0.0) * 1.0 - (v < 0.0) * 1.0


@njit(cache=True, error_model="numpy")
def integrate_block(c, nchunk, kind, x, y, th, vx, vy, w, m, inertia, fx, fy, tq, xref, yref,
                    dt, lam, band_half, v_top_new, yade_compat, acc):  # pragma: no cover
    """Integrate block ``c`` of the particles (``n c / nchunk`` to ``n (c + 1) / nchunk``)
    from the forces in ``fx, fy, tq``; the block's sums go to ``acc[c]``."""
    n = x.shape[0]
    lo = (n * c) // nchunk
    hi = (n * (c + 1)) // nchunk
    # block sums in locals (same order, same bits as summing into acc)
    damp_b = 0.0
    damp_r = 0.0
    ke_b = 0.0
    ke_r = 0.0
    work = 0.0
    ptop = 0.0
    pbot = 0.0
    md = 0.0
    for p in range(lo, hi):
        sfx = fx[p]
        sfy = fy[p]
        stq = tq[p]
        kd = kind[p]
        band = abs(x[p]) < band_half
        if kd == KIND_FREE:
            mp = m[p]
            ip = inertia[p]
            vx0 = vx[p]
            vy0 = vy[p]
            w0 = w[p]
            ax = sfx / mp
            ay = sfy / mp
            aw = stq / ip
            gx = 1.0 - lam * _sgn(ax * (vx0 + (0.5 * dt) * ax))
            gy = 1.0 - lam * _sgn(ay * (vy0 + (0.5 * dt) * ay))
            gw = 1.0 - lam * _sgn(aw * (w0 + (0.5 * dt) * aw))
            vx1 = vx0 + dt * (ax * gx)
            vy1 = vy0 + dt * (ay * gy)
            w1 = w0 + dt * (aw * gw)
            if yade_compat:
                dd = lam * dt * (abs(vx0) * abs(sfx) + abs(vy0) * abs(sfy) + abs(w0) * abs(stq))
            else:
                # work of the damping force -F (1 - g) over the step, at v_avg
                dd = dt * ((1.0 - gx) * sfx * 0.5 * (vx0 + vx1)
                           + (1.0 - gy) * sfy * 0.5 * (vy0 + vy1)
                           + (1.0 - gw) * stq * 0.5 * (w0 + w1))
            ek = 0.5 * mp * (vx0 * vx1 + vy0 * vy1) + 0.5 * ip * (w0 * w1)
            if band:
                damp_b += dd
                ke_b += ek
            else:
                damp_r += dd
                ke_r += ek
            vx[p] = vx1
            vy[p] = vy1
            w[p] = w1
            x[p] += vx1 * dt
            y[p] += vy1 * dt
            th[p] += w1 * dt
        elif kd == KIND_TOP:
            vyo = vy[p]
            ptop += sfy
            if yade_compat:
                dd = lam * dt * (abs(vx[p]) * abs(sfx) + abs(vyo) * abs(sfy))
                if band:
                    damp_b += dd
                else:
                    damp_r += dd
            vy1 = -v_top_new
            # the loader pushes on the specimen with -F
            work += -sfy * 0.5 * (vyo + vy1) * dt - sfx * vx[p] * dt
            vy[p] = vy1
            x[p] += vx[p] * dt
            y[p] += vy1 * dt
        elif kd == KIND_BOTTOM:
            pbot -= sfy
        ddx = x[p] - xref[p]
        ddy = y[p] - yref[p]
        d2 = ddx * ddx + ddy * ddy
        if d2 > md:
            md = d2
    acc[c, ACC_DAMPING_BAND] = damp_b
    acc[c, ACC_DAMPING_REST] = damp_r
    acc[c, ACC_KINETIC_BAND] = ke_b
    acc[c, ACC_KINETIC_REST] = ke_r
    acc[c, ACC_WORK] = work
    acc[c, ACC_P_TOP] = ptop
    acc[c, ACC_MAX_DISP2] = md
    acc[c, ACC_P_BOTTOM] = pbot


@njit(cache=True, error_model="numpy")
def integrate_clusters(m_start, m_list, lx, ly, cx, cy, cth, cvx, cvy, cw, cm, ci_,
                       x, y, th, vx, vy, w, fx, fy, tq, dt, lam, first_order,
                       band_half, yade_compat, out):  # pragma: no cover
    """Integrate rigid clusters as bodies and place their members (section 4.1, 8.3).

    ``out`` receives the damping and kinetic energy, band and rest (``CL_*``,
    :mod:`ctdem.dem.layout`).
    ``first_order`` selects pre-2018 YADE torque damping ``T (1 - lam sgn(T w))``.
    """
    nc = cx.shape[0]
    for c in range(nc):
        sfx = 0.0
        sfy = 0.0
        stq = 0.0
        for e in range(m_start[c], m_start[c + 1]):
            p = m_list[e]
            sfx += fx[p]
            sfy += fy[p]
            stq += tq[p] + ((x[p] - cx[c]) * fy[p] - (y[p] - cy[c]) * fx[p])
        reg = 0 if abs(cx[c]) < band_half else 1
        mc = cm[c]
        ic = ci_[c]
        vx0 = cvx[c]
        vy0 = cvy[c]
        w0 = cw[c]
        ax = sfx / mc
        ay = sfy / mc
        gx = 1.0 - lam * _sgn(ax * (vx0 + (0.5 * dt) * ax))
        gy = 1.0 - lam * _sgn(ay * (vy0 + (0.5 * dt) * ay))
        if first_order:
            tqd = stq * (1.0 - lam * _sgn(stq * w0))
            aw = tqd / ic
            gw = 1.0 - lam * _sgn(stq * w0)
        else:
            aw = stq / ic
            gw = 1.0 - lam * _sgn(aw * (w0 + (0.5 * dt) * aw))
            aw = aw * gw
        vx1 = vx0 + dt * (ax * gx)
        vy1 = vy0 + dt * (ay * gy)
        w1 = w0 + dt * aw
        if lam > 0.0:
            if yade_compat:
                out[CL_DAMPING_BAND + reg] += lam * dt * (abs(vx0) * abs(sfx) + abs(vy0) * abs(sfy)
                                        + abs(w0) * abs(stq))
            else:
                out[CL_DAMPING_BAND + reg] += dt * ((1.0 - gx) * sfx * 0.5 * (vx0 + vx1)
                                  + (1.0 - gy) * sfy * 0.5 * (vy0 + vy1)
                                  + (1.0 - gw) * stq * 0.5 * (w0 + w1))
        out[CL_KINETIC_BAND + reg] += 0.5 * mc * (vx0 * vx1 + vy0 * vy1) + 0.5 * ic * (w0 * w1)
        cvx[c] = vx1
        cvy[c] = vy1
        cw[c] = w1
        cx[c] += vx1 * dt
        cy[c] += vy1 * dt
        cth[c] += w1 * dt
        co = np.cos(cth[c])
        si = np.sin(cth[c])
        for e in range(m_start[c], m_start[c + 1]):
            p = m_list[e]
            ox = co * lx[p] - si * ly[p]
            oy = si * lx[p] + co * ly[p]
            x[p] = cx[c] + ox
            y[p] = cy[c] + oy
            vx[p] = vx1 - w1 * oy
            vy[p] = vy1 + w1 * ox
            w[p] = w1
            th[p] = cth[c]
