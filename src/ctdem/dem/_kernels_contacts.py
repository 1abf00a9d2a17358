"""Numba kernels of contact detection: cell grid, pair lists, merge, blocks.

Pairs are ``(i, j)`` with ``i < j``, sorted by the key ``i * n + j``.  Specimen
particles (``KIND_FREE``, ``KIND_MEMBER``) are binned in a cell grid; loading bodies
(``KIND_TOP``, ``KIND_BOTTOM``: the larger codes of :mod:`ctdem.codes`; a rod, a plate's
or a strip's spheres, possibly huge) seek their partners through the same grid, out to
their own radius plus the largest specimen radius (a huge rod covers the grid: every
specimen particle).  Members of one cluster never interact, nor do two loading bodies.

The grid's cell is sized by the median specimen radius, not the largest, and each pair is
sought from its larger particle (the higher index between equal radii): a particle of
radius r looks ``ceil((2 f r + pad) / h)`` cells around its own, which holds every
partner no larger than itself.  On equal spheres that is the one ring of a grid sized by
the largest radius, as before; on the paper's random mesostructure (0.05 to 6 mm) a cell of
the largest radius held some 250 fines, which every fine searched.
"""

import numpy as np
from numba import njit

from ctdem.codes import KIND_TOP

__all__ = ["find_pairs", "pairs_of", "merge_lists", "build_blocks", "pair_properties"]


@njit(cache=True)
def _may_interact(i, j, kind, cluster):
    if kind[i] >= KIND_TOP and kind[j] >= KIND_TOP:  # two loading bodies
        return False
    if cluster[i] >= 0 and cluster[i] == cluster[j]:
        return False
    return True


@njit(cache=True)
def find_pairs(x, y, r, kind, cluster, factor, pad):  # pragma: no cover
    """Pairs with ``|d| <= factor (ri + rj) + pad``, sorted by ``i * n + j``.

    Returns
    -------
    (ndarray, ndarray)
        int64 arrays ``i`` and ``j``.
    """
    n = x.shape[0]
    spec = np.zeros(n, dtype=np.bool_)
    xmin = np.inf
    ymin = np.inf
    xmax = -np.inf
    ymax = -np.inf
    for p in range(n):
        if kind[p] < KIND_TOP:  # a specimen particle
            spec[p] = True
            xmin = min(xmin, x[p])
            ymin = min(ymin, y[p])
            xmax = max(xmax, x[p])
            ymax = max(ymax, y[p])
    n_spec = max(int(spec.sum()), 1)
    r_cell = np.median(r[spec]) if spec.any() else 0.0
    r_spec_max = r[spec].max() if spec.any() else 0.0
    # at most about 4 cells per particle, however far fragments fly
    h = max(factor * 2.0 * r_cell + pad,
            np.sqrt(max(xmax - xmin, 0.0) * max(ymax - ymin, 0.0) / (4.0 * n_spec)), 1e-12)
    if xmin > xmax:
        xmin = 0.0
        xmax = 0.0
        ymin = 0.0
        ymax = 0.0
    ncx = int((xmax - xmin) / h) + 1
    ncy = int((ymax - ymin) / h) + 1
    ncell = ncx * ncy
    cell = np.full(n, -1, dtype=np.int64)
    count = np.zeros(ncell + 1, dtype=np.int64)
    for p in range(n):
        if spec[p]:
            cx = int((x[p] - xmin) / h)
            cy = int((y[p] - ymin) / h)
            cell[p] = cy * ncx + cx
            count[cell[p] + 1] += 1
    for q in range(ncell):
        count[q + 1] += count[q]
    fill = count[:-1].copy()
    members = np.empty(max(count[ncell], 1), dtype=np.int64)
    for p in range(n):
        if spec[p]:
            members[fill[cell[p]]] = p
            fill[cell[p]] += 1
    # two passes: count, then fill
    out_i = np.empty(0, dtype=np.int64)
    out_j = np.empty(0, dtype=np.int64)
    for rep in range(2):
        npair = 0
        for p in range(n):
            xp = x[p]
            yp = y[p]
            rp = r[p]
            if spec[p]:
                cx = int((xp - xmin) / h)
                cy = int((yp - ymin) / h)
                # cells within ceil(L / h) hold every partner within L: one ring when
                # the cell is the pair's own reach (equal radii), as the old grid's
                reach = max(int(np.ceil((factor * 2.0 * rp + pad) / h)), 1)
            else:
                # a loading body, perhaps off the grid: the cells within its reach of any
                # specimen particle (floor: a cell index below the grid is negative)
                cx = int(np.floor((xp - xmin) / h))
                cy = int(np.floor((yp - ymin) / h))
                reach = max(int(np.ceil((factor * (rp + r_spec_max) + pad) / h)), 1)
            gx0 = min(max(cx - reach, 0), ncx)
            gx1 = max(min(cx + reach + 1, ncx), gx0)
            for gy in range(max(cy - reach, 0), min(cy + reach + 1, ncy)):
                # the cells gx0 .. gx1 - 1 of a row hold consecutive members
                for e in range(count[gy * ncx + gx0], count[gy * ncx + gx1]):
                    o = members[e]
                    ro = r[o]
                    dx = x[o] - xp
                    dy = y[o] - yp
                    lim = factor * (rp + ro) + pad
                    # a specimen pair once, from its larger particle (the higher index
                    # between equal radii); a loader's partners all from the loader (& not
                    # and: no branch to mispredict on the cheap tests)
                    hit = (dx * dx + dy * dy <= lim * lim) & (
                        (not spec[p]) | (ro < rp) | ((ro == rp) & (o > p)))
                    if hit and _may_interact(p, o, kind, cluster):
                        if rep == 1:
                            out_i[npair] = min(p, o)
                            out_j[npair] = max(p, o)
                        npair += 1
        if rep == 0:
            out_i = np.empty(npair, dtype=np.int64)
            out_j = np.empty(npair, dtype=np.int64)
    key = out_i * n + out_j
    order = np.argsort(key, kind="mergesort")
    ki = out_i[order]
    kj = out_j[order]
    # a loader pair is found twice (from both sides only if both were loaders: excluded),
    # so keys are unique; keep the guard anyway
    keep = np.ones(ki.shape[0], dtype=np.bool_)
    for e in range(1, ki.shape[0]):
        if ki[e] == ki[e - 1] and kj[e] == kj[e - 1]:
            keep[e] = False
    return ki[keep], kj[keep]


@njit(cache=True)
def pairs_of(moved, x, y, r, kind, cluster, pad):  # pragma: no cover
    """Pairs of the particles ``moved`` with any other, ``|d| <= ri + rj + pad``.

    Every other particle is tested (``len(moved)`` times ``n`` tests: meant for a few moved
    particles, a local update of the list); a pair of two moved particles is found once.

    Returns
    -------
    (ndarray, ndarray)
        int64 arrays ``i < j``, sorted by ``i * n + j``.
    """
    n = x.shape[0]
    is_moved = np.zeros(n, dtype=np.bool_)
    for p in moved:
        is_moved[p] = True
    out_i = np.empty(0, dtype=np.int64)
    out_j = np.empty(0, dtype=np.int64)
    for rep in range(2):
        npair = 0
        for p in moved:
            for o in range(n):
                if o == p or (is_moved[o] and o < p) or not _may_interact(p, o, kind, cluster):
                    continue
                dx = x[o] - x[p]
                dy = y[o] - y[p]
                lim = r[p] + r[o] + pad
                if dx * dx + dy * dy <= lim * lim:
                    if rep == 1:
                        out_i[npair] = min(p, o)
                        out_j[npair] = max(p, o)
                    npair += 1
        if rep == 0:
            out_i = np.empty(npair, dtype=np.int64)
            out_j = np.empty(npair, dtype=np.int64)
    order = np.argsort(out_i * n + out_j, kind="mergesort")
    return out_i[order], out_j[order]


@njit(cache=True)
def merge_lists(n, old_i, old_j, old_state, new_i, new_j):  # pragma: no cover
    """Union of the real interactions of the old list and the pairs of the new list.

    Returns
    -------
    (ndarray, ndarray, ndarray)
        ``i``, ``j`` of the merged, sorted list and ``src``: the index of the row in the old
        list each merged row comes from (-1 for a new candidate).
    """
    no = old_i.shape[0]
    nn = new_i.shape[0]
    cap = no + nn
    mi = np.empty(cap, dtype=np.int64)
    mj = np.empty(cap, dtype=np.int64)
    src = np.empty(cap, dtype=np.int64)
    a = 0
    b = 0
    m = 0
    while a < no or b < nn:
        ka = old_i[a] * n + old_j[a] if a < no else -1
        kb = new_i[b] * n + new_j[b] if b < nn else -1
        if b >= nn or (a < no and ka < kb):
            if old_state[a] == 1:
                mi[m] = old_i[a]
                mj[m] = old_j[a]
                src[m] = a
                m += 1
            a += 1
        elif a >= no or kb < ka:
            mi[m] = new_i[b]
            mj[m] = new_j[b]
            src[m] = -1
            m += 1
            b += 1
        else:
            mi[m] = old_i[a]
            mj[m] = old_j[a]
            src[m] = a
            m += 1
            a += 1
            b += 1
    return mi[:m].copy(), mj[:m].copy(), src[:m].copy()


@njit(cache=True)
def build_blocks(n, nchunk, ci, cj):  # pragma: no cover
    """Each particle's interactions, and the ones that cross between blocks of particles.

    Block ``c`` holds the particles ``n c / nchunk`` to ``n (c + 1) / nchunk`` (integer
    division) and the interactions whose body 1 (``ci``) it holds; an interaction whose body 2
    lies in a later block is a crossing one (:mod:`ctdem.dem._kernels_law`).

    Parameters
    ----------
    n, nchunk : int
        Particles and blocks.
    ci, cj : (K,) int64 ndarray
        The interaction list, sorted by ``ci * n + cj``.

    Returns
    -------
    p_first : (n + 1,) int64 ndarray
        Particle ``p``'s interactions as body 1 are ``p_first[p]`` to ``p_first[p + 1]``.
    x_start : (nchunk + 1,) int64 ndarray
        Block ``c``'s crossing interactions are ``x_start[c]`` to ``x_start[c + 1]``.
    x_k : (M,) int64 ndarray
        The interaction of crossing ``m`` (ascending).
    x_slot : (M,) int64 ndarray
        Crossing ``m``'s slot in the incoming list of its body 2.
    in_start : (n + 1,) int64 ndarray
        CSR offsets of each particle's incoming crossing slots (in ascending ``m``).
    in_end : (nchunk,) int64 ndarray
        One past the last particle of block ``c`` with incoming slots (the block's first
        particle if none): the rest of the block has none.
    """
    nc = ci.shape[0]
    block = np.empty(n, dtype=np.int64)
    for c in range(nchunk):
        for p in range((n * c) // nchunk, (n * (c + 1)) // nchunk):
            block[p] = c
    p_first = np.zeros(n + 1, dtype=np.int64)
    x_start = np.zeros(nchunk + 1, dtype=np.int64)
    in_start = np.zeros(n + 1, dtype=np.int64)
    crossing = np.zeros(nc, dtype=np.bool_)
    for k in range(nc):
        c = block[ci[k]]
        p_first[ci[k] + 1] += 1
        if block[cj[k]] != c:
            crossing[k] = True
            x_start[c + 1] += 1
            in_start[cj[k] + 1] += 1
    in_end = np.empty(nchunk, dtype=np.int64)
    for c in range(nchunk):
        x_start[c + 1] += x_start[c]
        in_end[c] = (n * c) // nchunk
    for p in range(n):
        if in_start[p + 1] > 0:
            in_end[block[p]] = p + 1
        p_first[p + 1] += p_first[p]
        in_start[p + 1] += in_start[p]
    fill = in_start[:-1].copy()
    x_k = np.empty(x_start[nchunk], dtype=np.int64)
    x_slot = np.empty(x_start[nchunk], dtype=np.int64)
    m = 0
    for k in range(nc):
        if crossing[k]:
            x_k[m] = k
            x_slot[m] = fill[cj[k]]
            fill[cj[k]] += 1
            m += 1
    return p_first, x_start, x_k, x_slot, in_start, in_end


@njit(cache=True)
def pair_properties(ci, cj, r, mat, rule, e_mat, nu_mat, e_pair, nu_pair, t_mat, c_mat,
                    t_pair, c_pair, tanphi_pair):  # pragma: no cover
    """Stiffness, strengths and friction of each pair (physics-spec 1 and 8.4).

    ``rule`` 0 = ``pair`` (``kn = E_pair 2 ra rb/(ra + rb)``, ``ks = nu kn``, strengths from the
    pair tables times ``min(r)^2``), 1 = ``yade`` (harmonic per-material rule, evaluated left to
    right as YADE does; strengths ``min(T) min(r)^2``).

    Returns
    -------
    kn, ks, an, as_, tanphi : ndarray
    """
    nc = ci.shape[0]
    kn = np.empty(nc)
    ks = np.empty(nc)
    an = np.empty(nc)
    as_ = np.empty(nc)
    tp = np.empty(nc)
    for k in range(nc):
        i = ci[k]
        j = cj[k]
        ra = r[i]
        rb = r[j]
        ma = mat[i]
        mb = mat[j]
        rmin = min(ra, rb)
        if rule == 0:
            kn[k] = e_pair[ma, mb] * 2.0 * ra * rb / (ra + rb)
            ks[k] = nu_pair[ma, mb] * kn[k]
            an[k] = t_pair[ma, mb] * rmin * rmin
            as_[k] = c_pair[ma, mb] * rmin * rmin
        else:
            ea = e_mat[ma]
            eb = e_mat[mb]
            kn[k] = 2.0 * ea * ra * eb * rb / (ea * ra + eb * rb)
            va = nu_mat[ma]
            vb = nu_mat[mb]
            if va != 0.0 and vb != 0.0:
                ks[k] = 2.0 * ea * ra * va * eb * rb * vb / (ea * ra * va + eb * rb * vb)
            else:
                ks[k] = 0.0
            an[k] = min(t_mat[ma], t_mat[mb]) * rmin * rmin
            as_[k] = min(c_mat[ma], c_mat[mb]) * rmin * rmin
        tp[k] = tanphi_pair[ma, mb]
    return kn, ks, an, as_, tp
