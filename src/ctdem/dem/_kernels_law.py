"""Numba kernels of the contact law (physics-spec.md sections 2, 3 and 8.6).

One interaction ``k`` joins particles ``ci[k] < cj[k]`` ("body 1" and "body 2" of
YADE).  Every step each interaction is evaluated by itself: a candidate
(``state 0``) becomes a real contact when the spheres touch; a real contact
(``state 1``) gets its geometry, the shear increment, the bonded or frictional
Mohr-Coulomb law, and writes the force and torque each body gets into that body's slot
of the particles' CSR lists (``slot1[k]``, ``slot2[k]``: see
:func:`~ctdem.dem._kernels_contacts.build_csr`).  Every slot has one writer, so the
parallel loop has no races, and the gather in ``_kernels_integrate`` reads each
particle's slots in sequence.  On one thread, :func:`law_scatter` adds the forces to the
particles instead (no slots, no gather), in ascending interaction index, which is the
gather's order: the same bits.  Energies go to per-chunk accumulators summed
afterwards in chunk order: the bits do not depend on the number of threads.

Accumulator columns written here (``acc[chunk, col]``, :mod:`ctdem.dem.layout`): friction,
removed in tension, removed in shear and untracked (``yade_compat``), each ``ACC_*_BAND``
plus the region (0 band, 1 rest).  Break modes of ``b_mode``: :mod:`ctdem.codes`.
"""

import numpy as np
from numba import njit

from ctdem.codes import BREAK_NONE, BREAK_SHEAR, BREAK_TENSION
from ctdem.dem.layout import (
    ACC_FRICTION_BAND,
    ACC_REMOVED_SHEAR_BAND,
    ACC_REMOVED_TENSILE_BAND,
    ACC_UNTRACKED_BAND,
)

__all__ = ["law_slots", "law_scatter"]


@njit(cache=True, error_model="numpy", inline="always")
def _region(xc, band_half):
    """0 for the band ``|x| < band_half``, 1 for the rest (column offset)."""
    return 0 if abs(xc) < band_half else 1


@njit(cache=True, error_model="numpy", inline="always")
def _shear_energy_factor(d, rsum, yade_compat):
    """``1 / alpha = |d| / (r1 + r2)``: the shear spring's energy per ``|Fs|^2 / 2 ks``.

    The shear increment takes the relative translation times ``alpha = (r1 + r2) / |d|``
    and the spins times the radii, while the force acts with arms ``r - un/2``: for equal
    radii ``alpha (r - un/2) = r``, so the work the bodies do on the contact is
    ``Fs . dFs / (ks alpha)`` and the spring holds ``|Fs|^2 / (2 ks alpha)`` (exactly,
    at fixed ``|d|``; unequal radii leave a small non-conservative spin term).  At a bond
    with a gap (``u0 < 0``, ``alpha < 1``) ``|Fs|^2 / 2 ks`` books too little.  With
    ``yade_compat`` the factor is 1 (YADE's ``shearElastEnergy`` and ``shearDissip``).
    """
    if yade_compat:
        return 1.0
    return d / rsum


@njit(cache=True, error_model="numpy", inline="always")
def _write_slots(k, slot1, slot2, slot_fx, slot_fy, slot_tq, f2x, f2y, t1, t2):
    """Interaction ``k``'s force on body 2 ``(f2x, f2y)``, the opposite on body 1, and the two
    torques, into the bodies' CSR slots (the gather sums them in ascending ``k``).

    Body 1 gets ``-f2``: ``s + (-f)`` is ``s - f`` bit for bit, so the sums equal the
    one-thread scatter's ``fx[i] -= f2x``.
    """
    s1 = slot1[k]
    s2 = slot2[k]
    slot_fx[s1] = -f2x
    slot_fy[s1] = -f2y
    slot_tq[s1] = t1
    slot_fx[s2] = f2x
    slot_fy[s2] = f2y
    slot_tq[s2] = t2


@njit(cache=True, error_model="numpy")
def _law_chunk(c, nchunk, ci, cj, state, bond, u0, kn, ks, tanphi, an, as_, fn, fsx, fsy,
               cnx, cny, slot1, slot2, slot_fx, slot_fy, slot_tq, x, y, vx, vy, w, r, b_step,
               b_mode,
               dt, step, band_half, yade_compat, acc, scatter, fx, fy, tq):  # pragma: no cover
    nc = ci.shape[0]
    lo = (nc * c) // nchunk
    hi = (nc * (c + 1)) // nchunk
    for k in range(lo, hi):
        i = ci[k]
        j = cj[k]
        dx = x[j] - x[i]
        dy = y[j] - y[i]
        d2 = dx * dx + dy * dy
        ri = r[i]
        rj = r[j]
        rsum = ri + rj
        fresh = False
        if state[k] == 0:
            if rsum * rsum - d2 < 0.0:
                if not scatter:
                    _write_slots(k, slot1, slot2, slot_fx, slot_fy, slot_tq, 0.0, 0.0, 0.0, 0.0)
                continue
            # a new frictional contact (never a bond): fresh, unp = 0
            state[k] = 1
            fresh = True
            bond[k] = -1
            u0[k] = 0.0
            an[k] = 0.0
            as_[k] = 0.0
            fn[k] = 0.0
            fsx[k] = 0.0
            fsy[k] = 0.0
        d = np.sqrt(d2)
        inv_d = 1.0 / d
        nx = dx * inv_d
        ny = dy * inv_d
        un = rsum - d
        fnt = kn[k] * (un - u0[k])
        if -fnt > an[k]:
            b = bond[k]  # read at events only
            intact = b >= 0 and b_mode[b] == BREAK_NONE
            # energy held at the end of the previous step is what the contact loses; the
            # shear spring holds |Fs|^2 / (2 ks alpha) (see _shear_energy_factor)
            e_prev = 0.5 * fn[k] * fn[k] / kn[k]
            if ks[k] > 0.0:
                e_prev += 0.5 * (fsx[k] * fsx[k] + fsy[k] * fsy[k]) / ks[k] \
                    * _shear_energy_factor(d, rsum, yade_compat)
            reg = _region(x[i] + (ri - 0.5 * un) * nx, band_half)
            # tensile break of a bond, or a frictional contact pulled apart
            if intact:
                b_mode[b] = BREAK_TENSION
                b_step[b] = step
                an[k] = 0.0
                as_[k] = 0.0
                acc[c, ACC_REMOVED_TENSILE_BAND + reg] += e_prev
            else:
                acc[c, ACC_FRICTION_BAND + reg] += e_prev
            remove = yade_compat or un < min(0.0, u0[k])
            if remove:
                state[k] = 0
            fn[k] = 0.0
            fsx[k] = 0.0
            fsy[k] = 0.0
            cnx[k] = nx
            cny[k] = ny
            if not scatter:
                _write_slots(k, slot1, slot2, slot_fx, slot_fy, slot_tq, 0.0, 0.0, 0.0, 0.0)
            continue
        nforce = fnt
        # carry the stored shear force into the new tangent plane (first order)
        sx = fsx[k]
        sy = fsy[k]
        if not fresh:
            s = cnx[k] * ny - cny[k] * nx
            sx, sy = sx - s * sy, sy + s * sx
        # shear increment from the relative velocity at the contact (radii, alpha factor)
        alpha = rsum * inv_d
        rw = ri * w[i] + rj * w[j]
        rvx = alpha * (vx[j] - vx[i]) + rw * ny
        rvy = alpha * (vy[j] - vy[i]) - rw * nx
        vn = nx * rvx + ny * rvy
        sx -= ks[k] * ((rvx - vn * nx) * dt)
        sy -= ks[k] * ((rvy - vn * ny) * dt)
        cap = as_[k] + fnt * tanphi[k]
        if cap < 0.0:
            cap = 0.0
        fs2 = sx * sx + sy * sy
        if fs2 > cap * cap:  # |Fs| > cap, both >= 0 (strict)
            b = bond[k]  # read at events only
            intact = b >= 0 and b_mode[b] == BREAK_NONE
            fs = np.sqrt(fs2)
            reg = _region(x[i] + (ri - 0.5 * un) * nx, band_half)
            tx = sx
            ty = sy
            if intact:
                b_mode[b] = BREAK_SHEAR
                b_step[b] = step
                an[k] = 0.0
                as_[k] = 0.0
                cap = fnt * tanphi[k]
                if cap < 0.0:
                    cap = 0.0
            ratio = cap / fs
            sx = sx * ratio
            sy = sy * ratio
            if ks[k] > 0.0:
                slip = ((tx - sx) / ks[k]) * sx + ((ty - sy) / ks[k]) * sy
                if slip < 0.0:
                    slip = 0.0
                drop = 0.5 * (tx * tx + ty * ty - sx * sx - sy * sy) / ks[k]
                ef = _shear_energy_factor(d, rsum, yade_compat)
                slip *= ef
                drop *= ef
            else:
                slip = 0.0
                drop = 0.0
            if fnt < 0.0:
                nforce = 0.0
            if intact:
                if fnt < 0.0:
                    drop += 0.5 * fnt * fnt / kn[k]
                if yade_compat:
                    acc[c, ACC_FRICTION_BAND + reg] += slip
                    acc[c, ACC_UNTRACKED_BAND + reg] += drop - slip
                else:
                    acc[c, ACC_REMOVED_SHEAR_BAND + reg] += drop
            else:
                acc[c, ACC_FRICTION_BAND + reg] += slip
        fn[k] = nforce
        fsx[k] = sx
        fsy[k] = sy
        cnx[k] = nx
        cny[k] = ny
        # force on body 2; body 1 gets the opposite; torques with arms r - un/2
        f2x = nforce * nx + sx
        f2y = nforce * ny + sy
        a1 = ri - 0.5 * un
        a2 = rj - 0.5 * un
        cross1 = nx * (-f2y) - ny * (-f2x)
        if scatter:
            # serial only: add to the particles in ascending k, the order of the CSR gather
            # (a zero contribution never changes a sum that started at +0.0: same bits)
            fx[i] -= f2x
            fy[i] -= f2y
            tq[i] += a1 * cross1
            fx[j] += f2x
            fy[j] += f2y
            tq[j] += a2 * cross1
        else:
            _write_slots(k, slot1, slot2, slot_fx, slot_fy, slot_tq, f2x, f2y, a1 * cross1,
                         a2 * cross1)


@njit(cache=True, error_model="numpy")
def law_scatter(nchunk, ci, cj, state, bond, u0, kn, ks, tanphi, an, as_, fn, fsx, fsy,
                cnx, cny, x, y, vx, vy, w, r, b_step, b_mode,
                dt, step, band_half, yade_compat, acc, fx, fy, tq):  # pragma: no cover
    """Evaluate every interaction on one thread, adding forces and torques to ``fx, fy, tq``.

    ``fx, fy, tq`` must hold zeros on entry.  The per-particle sums follow ascending
    interaction index, as the gather of :func:`~ctdem.dem._kernels_integrate._integrate_chunk`
    does, so the bits equal :func:`law_slots` followed by the gather.
    """
    for c in range(nchunk):
        _law_chunk(c, nchunk, ci, cj, state, bond, u0, kn, ks, tanphi, an, as_, fn, fsx, fsy,
                   cnx, cny, ci, cj, fx, fx, fx, x, y, vx, vy, w, r, b_step, b_mode,
                   dt, step, band_half, yade_compat, acc, True, fx, fy, tq)


@njit(cache=True, error_model="numpy")
def law_slots(nchunk, ci, cj, state, bond, u0, kn, ks, tanphi, an, as_, fn, fsx, fsy,
              cnx, cny, slot1, slot2, slot_fx, slot_fy, slot_tq, x, y, vx, vy, w, r, b_step,
              b_mode, dt, step, band_half, yade_compat, acc):  # pragma: no cover
    """Evaluate every interaction, chunk after chunk, writing the CSR slots (one thread).

    The parallel step runs the same chunks under ``prange``
    (:func:`~ctdem.dem._kernels_step.advance_parallel`).
    """
    for c in range(nchunk):
        _law_chunk(c, nchunk, ci, cj, state, bond, u0, kn, ks, tanphi, an, as_, fn, fsx, fsy,
                   cnx, cny, slot1, slot2, slot_fx, slot_fy, slot_tq, x, y, vx, vy, w, r,
                   b_step, b_mode, dt, step, band_half, yade_compat, acc, False, slot_fx,
                   slot_fy, slot_tq)
