"""The step loop, in one Numba function so short steps pay no Python overhead.

Order of a step (YADE's engine order, physics-spec 4.4): contact law on positions
``x^n`` and mid-step velocities ``v^{n-1/2}`` -> loading control (top velocity for
this step) -> damping and leapfrog of free particles and loading bodies -> rigid clusters
-> ``t += dt``.  The loop returns early when a particle has moved more than half the skin
since the neighbour list was built.

The particles are cut into blocks (:mod:`ctdem.dem._kernels_law`).  A step is two loops over
the blocks: the interactions that cross between blocks, then each block's own law followed at
once by the block's integration (its forces are complete then, and its particles in cache);
the loading control, which reads positions and time only, runs between the two loops.
The parallel step spreads both loops over threads; both kernels do the same arithmetic in the
same order, so they give the same bits, and two joins per step are all the threads wait for.

Scalars in ``sc``, ``isc``, parameters in ``prm`` and the accumulators ``acc``, ``cl_out``:
see :mod:`ctdem.dem.layout`.

The step kernels (here, ``_kernels_law`` and ``_kernels_integrate``) compile with
``error_model="numpy"``: a division by zero gives inf or nan, as IEEE arithmetic does,
instead of a test before every division (about 3 % faster; the same bits for finite
values).  The run loop stops with a one-line error on non-finite values
(:mod:`ctdem.dem.driver`).
"""

from numba import njit, prange

from ctdem.dem._kernels_integrate import integrate_block, integrate_clusters
from ctdem.dem._kernels_law import law_block, law_crossing
from ctdem.dem._kernels_loading import top_velocity
from ctdem.dem.layout import (
    ACC_DAMPING_BAND,
    ACC_DAMPING_REST,
    ACC_FRICTION_BAND,
    ACC_KINETIC_BAND,
    ACC_KINETIC_REST,
    ACC_MAX_DISP2,
    ACC_P_BOTTOM,
    ACC_P_TOP,
    ACC_WORK,
    CL_DAMPING_BAND,
    CL_DAMPING_REST,
    CL_KINETIC_BAND,
    CL_KINETIC_REST,
    ISC_STEP,
    N_ACC_LAW,
    PRM_BAND_HALF,
    PRM_DAMPING,
    PRM_FIRST_ORDER,
    PRM_SKIN_HALF2,
    PRM_YADE_COMPAT,
    SC_DAMPING_BAND,
    SC_DAMPING_REST,
    SC_DT,
    SC_FRICTION_BAND,
    SC_KINETIC_BAND,
    SC_KINETIC_REST,
    SC_MAX_DISP2,
    SC_P,
    SC_P_BOTTOM,
    SC_T,
    SC_W,
)

__all__ = ["advance", "advance_parallel"]


@njit(cache=True, error_model="numpy")
def _reduce_step(sc, acc, cl_out):  # pragma: no cover
    """Add a step's block accumulators to the scalars, in row order; return the largest move.

    Summing in row order makes the bits independent of the thread count.
    """
    nrow = acc.shape[0]
    for col in range(N_ACC_LAW):
        tot = 0.0
        for c in range(nrow):
            tot += acc[c, ACC_FRICTION_BAND + col]
        sc[SC_FRICTION_BAND + col] += tot
    tot_b = 0.0
    tot_r = 0.0
    ke_b = 0.0
    ke_r = 0.0
    wk = 0.0
    pt = 0.0
    pb = 0.0
    md = 0.0
    for c in range(nrow):
        tot_b += acc[c, ACC_DAMPING_BAND]
        tot_r += acc[c, ACC_DAMPING_REST]
        ke_b += acc[c, ACC_KINETIC_BAND]
        ke_r += acc[c, ACC_KINETIC_REST]
        wk += acc[c, ACC_WORK]
        pt += acc[c, ACC_P_TOP]
        pb += acc[c, ACC_P_BOTTOM]
        if acc[c, ACC_MAX_DISP2] > md:
            md = acc[c, ACC_MAX_DISP2]
    sc[SC_DAMPING_BAND] += tot_b + cl_out[CL_DAMPING_BAND]
    sc[SC_DAMPING_REST] += tot_r + cl_out[CL_DAMPING_REST]
    sc[SC_W] += wk
    sc[SC_KINETIC_BAND] = ke_b + cl_out[CL_KINETIC_BAND]
    sc[SC_KINETIC_REST] = ke_r + cl_out[CL_KINETIC_REST]
    sc[SC_P] = pt
    sc[SC_P_BOTTOM] = pb
    sc[SC_MAX_DISP2] = md
    return md


@njit(cache=True, error_model="numpy")
def advance(nsteps, sc, isc, prm, acc, cl_out,
            ci, cj, state, bond, u0, kn, ks, tanphi, an, as_, fn, fsx, fsy, cnx, cny,
            p_first, x_start, x_k, x_slot, in_start, in_end, out_fx, out_fy, out_tq, in_fx,
            in_fy, in_tq, b_step, b_mode,
            kind, x, y, th, vx, vy, w, r, m, inertia, fx, fy, tq, xref, yref,
            cmod_left, cmod_right,
            m_start, m_list, lx, ly, cx, cy, cth, cvx, cvy, cw, cm, cinertia):  # pragma: no cover
    """Run up to ``nsteps`` steps; return (steps done, 1 if the list must be rebuilt)."""
    nchunk = x_start.shape[0] - 1
    lam = prm[PRM_DAMPING]
    band_half = prm[PRM_BAND_HALF]
    yade_compat = prm[PRM_YADE_COMPAT] != 0.0
    first_order = prm[PRM_FIRST_ORDER] != 0.0
    ncl = cx.shape[0]
    for s in range(nsteps):
        dt = sc[SC_DT]
        step = isc[ISC_STEP]
        acc[:, :] = 0.0
        for c in range(nchunk):
            law_crossing(c, nchunk, x_start, x_k, x_slot, ci, cj, state, bond, u0, kn,
                         ks, tanphi, an, as_, fn, fsx, fsy, cnx, cny, x, y, vx, vy, w, r,
                         b_step, b_mode, dt, step, band_half, yade_compat, acc, out_fx, out_fy,
                         out_tq, in_fx, in_fy, in_tq, fx, fy, tq)
        v = top_velocity(sc, prm, x, cmod_left, cmod_right, dt)
        for c in range(nchunk):
            law_block(c, nchunk, p_first, x_start, x_slot, in_start, in_end, ci, cj, state, bond,
                      u0, kn, ks, tanphi, an, as_, fn, fsx, fsy, cnx, cny, x, y, vx, vy, w, r,
                      b_step, b_mode, dt, step, band_half, yade_compat, acc, out_fx, out_fy, out_tq,
                      in_fx, in_fy, in_tq, fx, fy, tq)
            integrate_block(c, nchunk, kind, x, y, th, vx, vy, w, m, inertia, fx, fy, tq,
                            xref, yref, dt, lam, band_half, v, yade_compat, acc)
        cl_out[:] = 0.0
        if ncl > 0:
            integrate_clusters(m_start, m_list, lx, ly, cx, cy, cth, cvx, cvy, cw, cm,
                               cinertia, x, y, th, vx, vy, w, fx, fy, tq, dt, lam,
                               first_order, band_half, yade_compat, cl_out)
        md = _reduce_step(sc, acc, cl_out)
        sc[SC_T] += dt
        isc[ISC_STEP] = step + 1
        if md > prm[PRM_SKIN_HALF2]:
            return s + 1, 1
    return nsteps, 0


@njit(cache=True, error_model="numpy", parallel=True)
def advance_parallel(nsteps, sc, isc, prm, acc, cl_out,
            ci, cj, state, bond, u0, kn, ks, tanphi, an, as_, fn, fsx, fsy, cnx, cny,
            p_first, x_start, x_k, x_slot, in_start, in_end, out_fx, out_fy, out_tq, in_fx,
            in_fy, in_tq, b_step, b_mode,
            kind, x, y, th, vx, vy, w, r, m, inertia, fx, fy, tq, xref, yref,
            cmod_left, cmod_right,
            m_start, m_list, lx, ly, cx, cy, cth, cvx, cvy, cw, cm, cinertia):  # pragma: no cover
    """:func:`advance` with the block loops spread over threads (same bits)."""
    nchunk = x_start.shape[0] - 1
    lam = prm[PRM_DAMPING]
    band_half = prm[PRM_BAND_HALF]
    yade_compat = prm[PRM_YADE_COMPAT] != 0.0
    first_order = prm[PRM_FIRST_ORDER] != 0.0
    ncl = cx.shape[0]
    for s in range(nsteps):
        dt = sc[SC_DT]
        step = isc[ISC_STEP]
        acc[:, :] = 0.0
        for c in prange(nchunk):
            law_crossing(c, nchunk, x_start, x_k, x_slot, ci, cj, state, bond, u0, kn,
                         ks, tanphi, an, as_, fn, fsx, fsy, cnx, cny, x, y, vx, vy, w, r,
                         b_step, b_mode, dt, step, band_half, yade_compat, acc, out_fx, out_fy,
                         out_tq, in_fx, in_fy, in_tq, fx, fy, tq)
        v = top_velocity(sc, prm, x, cmod_left, cmod_right, dt)
        for c in prange(nchunk):
            law_block(c, nchunk, p_first, x_start, x_slot, in_start, in_end, ci, cj, state, bond,
                      u0, kn, ks, tanphi, an, as_, fn, fsx, fsy, cnx, cny, x, y, vx, vy, w, r,
                      b_step, b_mode, dt, step, band_half, yade_compat, acc, out_fx, out_fy, out_tq,
                      in_fx, in_fy, in_tq, fx, fy, tq)
            integrate_block(c, nchunk, kind, x, y, th, vx, vy, w, m, inertia, fx, fy, tq,
                            xref, yref, dt, lam, band_half, v, yade_compat, acc)
        cl_out[:] = 0.0
        if ncl > 0:
            integrate_clusters(m_start, m_list, lx, ly, cx, cy, cth, cvx, cvy, cw, cm,
                               cinertia, x, y, th, vx, vy, w, fx, fy, tq, dt, lam,
                               first_order, band_half, yade_compat, cl_out)
        md = _reduce_step(sc, acc, cl_out)
        sc[SC_T] += dt
        isc[ISC_STEP] = step + 1
        if md > prm[PRM_SKIN_HALF2]:
            return s + 1, 1
    return nsteps, 0
