"""Numba kernels of the contact law (physics-spec.md sections 2, 3 and 8.6).

One interaction ``k`` joins particles ``ci[k] < cj[k]`` ("body 1" and "body 2" of
YADE).  Every step each interaction is evaluated by itself (:func:`_law_range`): a candidate
(``state 0``) becomes a real contact when the spheres touch; a real contact (``state 1``)
gets its geometry, the shear increment, the bonded or frictional Mohr-Coulomb law, and
gives the force on body 2 (body 1 gets the opposite) and the two torques.

The particles are cut into ``nchunk`` blocks of consecutive indices, and an interaction
belongs to the block of its body 1 (the list is sorted by ``ci``, so each particle's
interactions as body 1 are consecutive, from ``p_first[p]``).  Most interactions join two
particles of one block; the few whose body 2 lies in a later block are listed apart
("crossing": ``x_k``,
:func:`~ctdem.dem._kernels_contacts.build_blocks`).  A step evaluates the crossing ones
first (:func:`law_crossing`: each body's share into a slot of its own), then each block by
itself (:func:`law_block`): its particles' sums start from their incoming crossing slots,
and the block's own interactions add straight into the particle sums.  Every particle's
forces are summed in ascending interaction index whatever the number of threads (a block has
one writer), so the bits do not depend on the thread count and equal one pass over the whole
list adding each interaction to both bodies.  A block's forces are complete when
:func:`law_block` returns, so the step integrates the block at once, while its particles
are in cache (:mod:`ctdem.dem._kernels_step`).

Energies go to per-block accumulator rows (``acc[acc_row, col]``: block ``c``'s own interactions
to row ``c``, its crossing ones to row ``nchunk + c``), summed afterwards in row order.
Columns written here (:mod:`ctdem.dem.layout`): friction, removed in tension, removed in shear
and untracked (``yade_compat``), each ``ACC_*_BAND`` plus the region (0 band, 1 rest).  Break
modes of ``b_mode``: :mod:`ctdem.codes`.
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

__all__ = ["law_crossing", "law_block", "compute_forces"]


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


@njit(cache=True, error_model="numpy")
def _law_range(lo, hi, acc_row, p_first, k_of, p_hi, m, x_slot, ci, cj, state, bond, u0, kn,
               ks, tanphi, an, as_, fn, fsx, fsy, cnx, cny, x, y, vx, vy, w, r, b_step, b_mode,
               dt, step, band_half, yade_compat, acc, out_fx, out_fy, out_tq, in_fx, in_fy,
               in_tq, fx, fy, tq):  # pragma: no cover
    """Evaluate interactions, updating their state; events' energies go to ``acc[acc_row]``.

    With an array ``k_of``, ``lo .. hi`` are crossing numbers ``m`` (interaction ``k_of[m]``),
    whose shares go to ``out_*[m]`` (body 1) and ``in_*[x_slot[m]]`` (body 2).  With
    ``k_of=None``, ``lo .. hi`` are the particles of a block that ends before ``p_hi``, each
    with its interactions as body 1 (``p_first[p]`` to ``p_first[p + 1]``): a crossing one
    (body 2 at ``p_hi`` or later, evaluated already; the block's first is crossing number
    ``m``, the next ``m + 1``, ...) adds its ``out_*`` to body 1, any other adds to both
    bodies' ``fx, fy, tq``.  Body 1's values are read once and its sums kept in registers over
    its run of interactions (no other one of the run adds to it: body 2 has the larger index).
    The per-interaction code is written once; Numba compiles one loop for each case
    (``k_of is None`` is known at compile time), with no call inside it.
    """
    crossing = k_of is not None
    for a in range(lo, hi):
        if crossing:
            i = ci[k_of[a]]
            e_lo = a
            e_hi = a + 1
        else:
            i = a
            e_lo = p_first[i]
            e_hi = p_first[i + 1]
        xi = x[i]
        yi = y[i]
        vxi = vx[i]
        vyi = vy[i]
        wi = w[i]
        ri = r[i]
        sfx = 0.0
        sfy = 0.0
        stq = 0.0
        if not crossing:
            sfx = fx[i]
            sfy = fy[i]
            stq = tq[i]
        for e in range(e_lo, e_hi):
            if crossing:
                k = k_of[e]
            else:
                k = e
                if cj[k] >= p_hi:
                    sfx -= out_fx[m]
                    sfy -= out_fy[m]
                    stq += out_tq[m]
                    m += 1
                    continue
            j = cj[k]
            dx = x[j] - xi
            dy = y[j] - yi
            d2 = dx * dx + dy * dy
            rj = r[j]
            rsum = ri + rj
            fresh = False
            if state[k] == 0:
                if rsum * rsum - d2 < 0.0:
                    if crossing:  # no force: zeros in the slots
                        out_fx[e] = 0.0
                        out_fy[e] = 0.0
                        out_tq[e] = 0.0
                        s_in = x_slot[e]
                        in_fx[s_in] = 0.0
                        in_fy[s_in] = 0.0
                        in_tq[s_in] = 0.0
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
                reg = _region(xi + (ri - 0.5 * un) * nx, band_half)
                # tensile break of a bond, or a frictional contact pulled apart
                if intact:
                    b_mode[b] = BREAK_TENSION
                    b_step[b] = step
                    an[k] = 0.0
                    as_[k] = 0.0
                    acc[acc_row, ACC_REMOVED_TENSILE_BAND + reg] += e_prev
                else:
                    acc[acc_row, ACC_FRICTION_BAND + reg] += e_prev
                remove = yade_compat or un < min(0.0, u0[k])
                if remove:
                    state[k] = 0
                fn[k] = 0.0
                fsx[k] = 0.0
                fsy[k] = 0.0
                cnx[k] = nx
                cny[k] = ny
                if crossing:  # no force: zeros in the slots
                    out_fx[e] = 0.0
                    out_fy[e] = 0.0
                    out_tq[e] = 0.0
                    s_in = x_slot[e]
                    in_fx[s_in] = 0.0
                    in_fy[s_in] = 0.0
                    in_tq[s_in] = 0.0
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
            rw = ri * wi + rj * w[j]
            rvx = alpha * (vx[j] - vxi) + rw * ny
            rvy = alpha * (vy[j] - vyi) - rw * nx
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
                reg = _region(xi + (ri - 0.5 * un) * nx, band_half)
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
                        acc[acc_row, ACC_FRICTION_BAND + reg] += slip
                        acc[acc_row, ACC_UNTRACKED_BAND + reg] += drop - slip
                    else:
                        acc[acc_row, ACC_REMOVED_SHEAR_BAND + reg] += drop
                else:
                    acc[acc_row, ACC_FRICTION_BAND + reg] += slip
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
            if crossing:
                out_fx[e] = f2x
                out_fy[e] = f2y
                out_tq[e] = a1 * cross1
                s_in = x_slot[e]
                in_fx[s_in] = f2x
                in_fy[s_in] = f2y
                in_tq[s_in] = a2 * cross1
            else:
                # both bodies, in ascending k (a contact without force adds nothing: a zero would
                # not change a sum that started at +0.0 either)
                sfx -= f2x
                sfy -= f2y
                stq += a1 * cross1
                fx[j] += f2x
                fy[j] += f2y
                tq[j] += a2 * cross1
        if not crossing:
            fx[i] = sfx
            fy[i] = sfy
            tq[i] = stq


@njit(cache=True, error_model="numpy")
def law_crossing(c, nchunk, x_start, x_k, x_slot, ci, cj, state, bond, u0, kn, ks,
                 tanphi, an, as_, fn, fsx, fsy, cnx, cny, x, y, vx, vy, w, r, b_step, b_mode,
                 dt, step, band_half, yade_compat, acc, out_fx, out_fy, out_tq, in_fx, in_fy,
                 in_tq, fx, fy, tq):  # pragma: no cover
    """Evaluate block ``c``'s interactions whose body 2 lies in a later block.

    Crossing ``m`` (interaction ``x_k[m]``) leaves the force on body 2 and body 1's torque in
    ``out_fx, out_fy, out_tq[m]`` (body 1's block adds them in :func:`law_block`) and body 2's
    share in its slot ``x_slot[m]`` of ``in_fx, in_fy, in_tq`` (body 2's incoming list).
    Energies go to ``acc[nchunk + c]``; ``fx, fy, tq`` are not touched.
    """
    _law_range(x_start[c], x_start[c + 1], nchunk + c, x_k, x_k, 0, 0, x_slot, ci, cj,
               state, bond, u0, kn, ks, tanphi, an, as_, fn, fsx, fsy, cnx, cny, x, y, vx, vy, w, r,
               b_step, b_mode, dt, step, band_half, yade_compat, acc, out_fx, out_fy, out_tq,
               in_fx, in_fy, in_tq, fx, fy, tq)


@njit(cache=True, error_model="numpy")
def law_block(c, nchunk, p_first, x_start, x_slot, in_start, in_end, ci, cj, state, bond, u0, kn,
              ks, tanphi, an, as_, fn, fsx, fsy, cnx, cny, x, y, vx, vy, w, r, b_step, b_mode, dt,
              step, band_half, yade_compat, acc, out_fx, out_fy, out_tq, in_fx, in_fy, in_tq, fx,
              fy, tq):  # pragma: no cover
    """The forces and torques on block ``c``'s particles, into ``fx, fy, tq``.

    Each particle's sum starts from its incoming crossing slots, in ascending interaction
    index (they come before every interaction of its own block, whose body 1 has a larger
    index than theirs); then the block's interactions add to both bodies in ascending index,
    a crossing one to body 1 only (from :func:`law_crossing`'s ``out_*``).
    """
    n = x.shape[0]
    p_lo = (n * c) // nchunk
    p_hi = (n * (c + 1)) // nchunk
    for p in range(p_lo, in_end[c]):
        sfx = 0.0
        sfy = 0.0
        stq = 0.0
        for e in range(in_start[p], in_start[p + 1]):
            sfx += in_fx[e]
            sfy += in_fy[e]
            stq += in_tq[e]
        fx[p] = sfx
        fy[p] = sfy
        tq[p] = stq
    for p in range(in_end[c], p_hi):  # no incoming slots
        fx[p] = 0.0
        fy[p] = 0.0
        tq[p] = 0.0
    _law_range(p_lo, p_hi, c, p_first, None, p_hi, x_start[c], x_slot, ci, cj, state, bond,
               u0, kn, ks, tanphi, an, as_, fn, fsx, fsy, cnx, cny, x, y, vx, vy, w, r, b_step,
               b_mode, dt, step, band_half, yade_compat, acc, out_fx, out_fy, out_tq, in_fx,
               in_fy, in_tq, fx, fy, tq)


@njit(cache=True, error_model="numpy")
def compute_forces(nchunk, p_first, x_start, x_k, x_slot, in_start, in_end, ci, cj, state, bond,
                   u0, kn, ks, tanphi, an, as_, fn, fsx, fsy, cnx, cny, x, y, vx, vy, w, r,
                   b_step, b_mode, dt, step, band_half, yade_compat, acc, out_fx, out_fy,
                   out_tq, in_fx, in_fy, in_tq, fx, fy, tq):  # pragma: no cover
    """Evaluate every interaction and sum the forces and torques on every particle, on one
    thread: the law of a step without its integration (tests, ``solver_step.py --split``).
    """
    for c in range(nchunk):
        law_crossing(c, nchunk, x_start, x_k, x_slot, ci, cj, state, bond, u0, kn, ks,
                     tanphi, an, as_, fn, fsx, fsy, cnx, cny, x, y, vx, vy, w, r, b_step,
                     b_mode, dt, step, band_half, yade_compat, acc, out_fx, out_fy, out_tq,
                     in_fx, in_fy, in_tq, fx, fy, tq)
    for c in range(nchunk):
        law_block(c, nchunk, p_first, x_start, x_slot, in_start, in_end, ci, cj, state, bond, u0,
                  kn, ks, tanphi, an, as_, fn, fsx, fsy, cnx, cny, x, y, vx, vy, w, r, b_step,
                  b_mode, dt, step, band_half, yade_compat, acc, out_fx, out_fy, out_tq, in_fx,
                  in_fy, in_tq, fx, fy, tq)
