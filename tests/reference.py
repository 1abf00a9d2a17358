"""NumPy references of solver kernels, written from physics-spec.md, for tests on tiny inputs.

Plain vectorised NumPy, one expression per line of the spec, so that a reader can check it
against the spec without reading the Numba kernels.
"""

import numpy as np

__all__ = ["law_step"]


def law_step(ci, cj, state, bond, u0, kn, ks, tanphi, an, as_, fsx, fsy, cnx, cny,
             x, y, vx, vy, w, r, b_mode, dt):
    """One evaluation of the bonded Mohr-Coulomb law (physics-spec 2.1, 3, 8.6) on every pair.

    Parameters
    ----------
    ci, cj : (K,) int ndarray
        Body 1 and body 2 of each interaction.
    state : (K,) int ndarray
        0 candidate (becomes a fresh frictional contact if the spheres touch), 1 real.
    bond : (K,) int ndarray
        Bond index or -1; ``b_mode[bond] == 0`` is an intact bond.
    u0, kn, ks, tanphi, an, as_ : (K,) ndarray
        Reference overlap (m), stiffnesses (N/m), friction, tensile and shear strengths (N).
    fsx, fsy, cnx, cny : (K,) ndarray
        Stored shear force on body 2 (N) and the normal of the previous step.
    x, y, vx, vy, w, r : (N,) ndarray
        Positions (m), mid-step velocities (m/s, rad/s), radii (m).
    b_mode : (B,) int ndarray
    dt : float
        Time step (s).

    Returns
    -------
    dict
        ``fn, fsx, fsy`` (stored forces after the law), ``fx, fy, tq`` (per particle sums),
        ``tensile, shear`` (bonds broken in this evaluation, bool per interaction), ``active``
        (contacts that carry force).
    """
    dx = x[cj] - x[ci]
    dy = y[cj] - y[ci]
    d2 = dx * dx + dy * dy
    rsum = r[ci] + r[cj]
    touching = ~(rsum * rsum - d2 < 0.0)
    fresh = (state == 0) & touching
    live = (state == 1) | fresh
    bond = np.where(fresh, -1, bond)
    u0 = np.where(fresh, 0.0, u0)
    an = np.where(fresh, 0.0, an)
    as_ = np.where(fresh, 0.0, as_)
    fsx = np.where(fresh, 0.0, fsx)
    fsy = np.where(fresh, 0.0, fsy)
    d = np.sqrt(d2)
    inv_d = 1.0 / d
    nx = dx * inv_d
    ny = dy * inv_d
    un = rsum - d
    fnt = kn * (un - u0)                                       # trial, compression > 0
    intact = (bond >= 0) & (b_mode[np.maximum(bond, 0)] == 0)
    tens = live & (-fnt > an)                                  # tensile test first
    act = live & ~tens
    s = cnx * ny - cny * nx                                    # first-order rotation
    sx = np.where(fresh, fsx, fsx - s * fsy)
    sy = np.where(fresh, fsy, fsy + s * fsx)
    alpha = rsum * inv_d                                       # YADE's alpha factor
    rw = r[ci] * w[ci] + r[cj] * w[cj]
    rvx = alpha * (vx[cj] - vx[ci]) + rw * ny
    rvy = alpha * (vy[cj] - vy[ci]) - rw * nx
    vn = nx * rvx + ny * rvy
    sx = sx - ks * ((rvx - vn * nx) * dt)
    sy = sy - ks * ((rvy - vn * ny) * dt)
    cap = np.maximum(as_ + fnt * tanphi, 0.0)                  # signed Fn
    over = act & (sx * sx + sy * sy > cap * cap)               # strict
    shear = over & intact
    cap = np.where(shear, np.maximum(fnt * tanphi, 0.0), cap)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(over, cap / np.sqrt(sx * sx + sy * sy), 1.0)
    sx = np.where(over, sx * ratio, sx)
    sy = np.where(over, sy * ratio, sy)
    nforce = np.where(over & (fnt < 0.0), 0.0, fnt)
    f2x = np.where(act, nforce * nx + sx, 0.0)
    f2y = np.where(act, nforce * ny + sy, 0.0)
    cross1 = nx * (-f2y) - ny * (-f2x)
    ti = np.where(act, (r[ci] - 0.5 * un) * cross1, 0.0)       # arms r - un/2
    tj = np.where(act, (r[cj] - 0.5 * un) * cross1, 0.0)
    n = x.size
    fx = np.zeros(n)
    fy = np.zeros(n)
    tq = np.zeros(n)
    np.add.at(fx, ci, -f2x)
    np.add.at(fx, cj, f2x)
    np.add.at(fy, ci, -f2y)
    np.add.at(fy, cj, f2y)
    np.add.at(tq, ci, ti)
    np.add.at(tq, cj, tj)
    return {"fn": np.where(act, nforce, 0.0), "fsx": np.where(act, sx, 0.0),
            "fsy": np.where(act, sy, 0.0), "fx": fx, "fy": fy, "tq": tq,
            "tensile": tens & intact, "shear": shear, "active": act}
