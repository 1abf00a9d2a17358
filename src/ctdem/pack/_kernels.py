"""Numba kernels of the packing stage: cell grid, advancing-front packing, contact pairs.

Only ``@njit(cache=True)`` functions on plain float64/int64 arrays live here; the checked
public API is :mod:`ctdem.pack`.  No globals: every constant is an argument.

The cell grid registers every disc in each cell its bounding box covers, so a few very
large discs (random aggregates up to 12 mm) live beside many small ones without a coarse
grid.  Cells hold singly linked lists (``head`` per cell, ``nxt``/``who`` per entry); the
entry arrays grow by doubling.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = [
    "grid_insert",
    "domain_distance",
    "advance_front",
    "contact_pairs",
    "surface_gaps",
    "union_moments",
]


@njit(cache=True)
def grid_insert(k, x, y, r, bx0, by0, cs, nx, ny, head, nxt, who, n_entries):  # pragma: no cover
    """Register disc ``k`` in every cell its bounding box touches.

    Returns the (possibly reallocated) ``nxt``, ``who`` and the new entry count.
    """
    i0 = max(int((x[k] - r[k] - bx0) / cs), 0)
    i1 = min(int((x[k] + r[k] - bx0) / cs), nx - 1)
    j0 = max(int((y[k] - r[k] - by0) / cs), 0)
    j1 = min(int((y[k] + r[k] - by0) / cs), ny - 1)
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            if n_entries == nxt.shape[0]:
                grown_n = np.empty(2 * n_entries, np.int64)
                grown_w = np.empty(2 * n_entries, np.int64)
                grown_n[:n_entries] = nxt[:n_entries]
                grown_w[:n_entries] = who[:n_entries]
                nxt = grown_n
                who = grown_w
            c = j * nx + i
            who[n_entries] = k
            nxt[n_entries] = head[c]
            head[c] = n_entries
            n_entries += 1
    return nxt, who, n_entries


@njit(cache=True)
def domain_distance(px, py, dist, gx0, gy0, gh):  # pragma: no cover
    """Bilinear interpolation of the distance-to-boundary grid; -1e30 outside it."""
    fx = (px - gx0) / gh
    fy = (py - gy0) / gh
    ny, nx = dist.shape
    if fx < 0.0 or fy < 0.0 or fx > nx - 1 or fy > ny - 1:
        return -1e30
    i = min(int(fx), nx - 2)
    j = min(int(fy), ny - 2)
    tx = fx - i
    ty = fy - j
    return ((1.0 - tx) * (1.0 - ty) * dist[j, i] + tx * (1.0 - ty) * dist[j, i + 1]
            + (1.0 - tx) * ty * dist[j + 1, i] + tx * ty * dist[j + 1, i + 1])


@njit(cache=True)
def _free(px, py, pr, x, y, r, bx0, by0, cs, nx, ny, head, nxt, who,
          overlap_tol):  # pragma: no cover
    """True when a disc (px, py, pr) overlaps no registered disc by more than overlap_tol."""
    i0 = max(int((px - pr - bx0) / cs), 0)
    i1 = min(int((px + pr - bx0) / cs), nx - 1)
    j0 = max(int((py - pr - by0) / cs), 0)
    j1 = min(int((py + pr - by0) / cs), ny - 1)
    for j in range(j0, j1 + 1):
        for i in range(i0, i1 + 1):
            e = head[j * nx + i]
            while e >= 0:
                k = who[e]
                dx = px - x[k]
                dy = py - y[k]
                reach = pr + r[k] - overlap_tol
                if dx * dx + dy * dy < reach * reach:
                    return False
                e = nxt[e]
    return True


@njit(cache=True)
def _valid(px, py, rr, x, y, r, nbuf, n_list, complete, bx0, by0, cs, nx, ny, head, nxt, who,
           overlap_tol, dist, gx0, gy0, gh, domain_tol, box_x1, box_y1,
           max_depth):  # pragma: no cover
    """True when a disc at (px, py) of radius rr is in the box and domain and overlaps nothing.

    Its centre must also lie within ``max_depth`` of the domain boundary.
    """
    if px - rr < bx0 or py - rr < by0 or px + rr > box_x1 or py + rr > box_y1:
        return False
    depth = domain_distance(px, py, dist, gx0, gy0, gh)
    if depth < rr - domain_tol or depth > max_depth:
        return False
    if not complete:
        return _free(px, py, rr, x, y, r, bx0, by0, cs, nx, ny, head, nxt, who, overlap_tol)
    for q in range(n_list):
        k = nbuf[q]
        dx = px - x[k]
        dy = py - y[k]
        reach = rr + r[k] - overlap_tol
        if dx * dx + dy * dy < reach * reach:
            return False
    return True


@njit(cache=True)
def _best_position(a, rr, x, y, r, ox, oy, bx0, by0, cs, nx, ny, head, nxt, who, stamp, query,
                   dist, gx0, gy0, gh, domain_tol, overlap_tol, box_x1, box_y1,
                   nbuf, max_depth):  # pragma: no cover
    """The valid position of a disc of radius rr tangent to disc ``a`` and one neighbour.

    Among all positions tangent to ``a`` and to a neighbour ``b``, free of overlap and
    inside the domain, returns the one nearest to ``a``'s origin.  With no neighbour in
    reach (a lone seed), or none of those positions free around a disc more than twice as
    large, positions tangent to ``a`` alone are tried.  Returns
    (found, px, py).  ``nbuf`` is scratch for the neighbour list: every disc that can
    overlap such a position is a neighbour, so a position is tested against the list only
    (against the cell grid when the list overflowed).
    """
    reach = r[a] + 2.0 * rr
    i0 = max(int((x[a] - reach - bx0) / cs), 0)
    i1 = min(int((x[a] + reach - bx0) / cs), nx - 1)
    j0 = max(int((y[a] - reach - by0) / cs), 0)
    j1 = min(int((y[a] + reach - by0) / cs), ny - 1)
    ra = r[a] + rr
    # 1. every disc that can touch or overlap a disc of radius rr tangent to a
    n_neigh = 0
    complete = True
    cap = nbuf.shape[0]
    for j in range(j0, j1 + 1):
        cy0 = by0 + j * cs - y[a]
        fy = max(cy0 * cy0, (cy0 + cs) * (cy0 + cs))
        for i in range(i0, i1 + 1):
            cx0 = bx0 + i * cs - x[a]
            fx = max(cx0 * cx0, (cx0 + cs) * (cx0 + cs))
            if fx + fy < r[a] * r[a]:
                continue  # the cell lies inside a: nothing but a is there
            e = head[j * nx + i]
            while e >= 0:
                b = who[e]
                e = nxt[e]
                if b == a or stamp[b] == query:
                    continue
                stamp[b] = query
                dx = x[b] - x[a]
                dy = y[b] - y[a]
                rb = r[b] + rr
                if dx * dx + dy * dy >= (ra + rb) * (ra + rb):
                    continue
                if n_neigh < cap:
                    nbuf[n_neigh] = b
                else:
                    complete = False
                n_neigh += 1
    n_list = min(n_neigh, cap)
    if n_list > 48:  # long lists (around large discs): the cell grid is cheaper
        complete = False
    best = 1e300
    bx = 0.0
    by = 0.0
    found = False
    # 2. positions tangent to a and one neighbour
    for q in range(n_list):
        b = nbuf[q]
        dx = x[b] - x[a]
        dy = y[b] - y[a]
        d2 = dx * dx + dy * dy
        rb = r[b] + rr
        if d2 <= (ra - rb) * (ra - rb):
            continue
        d = np.sqrt(d2)
        along = (ra * ra - rb * rb + d2) / (2.0 * d)
        h2 = ra * ra - along * along
        if h2 <= 0.0:
            continue
        h = np.sqrt(h2)
        ux = dx / d
        uy = dy / d
        for side in (-1.0, 1.0):
            px = x[a] + along * ux - side * h * uy
            py = y[a] + along * uy + side * h * ux
            score = (px - ox) * (px - ox) + (py - oy) * (py - oy)
            if score >= best:
                continue
            if _valid(px, py, rr, x, y, r, nbuf, n_list, complete, bx0, by0, cs, nx, ny, head,
                      nxt, who, overlap_tol, dist, gx0, gy0, gh, domain_tol, box_x1, box_y1,
                      max_depth):
                best = score
                bx = px
                by = py
                found = True
    # 3. a lone seed, or a large disc whose free perimeter no neighbour reaches: positions
    #    tangent to a alone, around it
    if n_neigh == 0 or (not found and r[a] > 2.0 * rr):
        n_ang = 12 if n_neigh == 0 else min(64, max(12, int(np.pi * r[a] / rr)))
        for k in range(n_ang):
            ang = 2.0 * np.pi * k / n_ang
            px = x[a] + ra * np.cos(ang)
            py = y[a] + ra * np.sin(ang)
            score = (px - ox) * (px - ox) + (py - oy) * (py - oy)
            if score >= best:
                continue
            if _valid(px, py, rr, x, y, r, nbuf, n_list, complete, bx0, by0, cs, nx, ny, head,
                      nxt, who, overlap_tol, dist, gx0, gy0, gh, domain_tol, box_x1, box_y1,
                      max_depth):
                best = score
                bx = px
                by = py
                found = True
    return found, bx, by


@njit(cache=True)
def advance_front(x, y, r, klass, ox, oy, n, queue, q_head, q_tail,
                  streams, stream_start, stream_end, stream_ptr, target_share, placed_area,
                  bx0, by0, cs, nx, ny, head, nxt, who, n_entries, stamp,
                  dist, gx0, gy0, gh, domain_tol, overlap_tol, excess, hard_excess, defer,
                  max_defer, max_depth):  # pragma: no cover
    """Grow the packing from the discs in ``queue[q_head:q_tail]`` until the front closes.

    Each active disc ``a`` (first in, first out) receives new discs tangent to itself and a
    neighbour until none fits; then the next active disc is taken.  The radius of the
    next disc comes from the size class furthest below its target share of the placed
    area (``target_share``), so every class keeps its share all along; when that class's
    next disc does not fit, the others are tried in order of deficit.

    Parameters
    ----------
    x, y, r : (M,) float64
        Disc arrays with capacity M; the first ``n`` are in use (and registered in the grid).
    klass : (M,) int64
        Size class of each placed disc (-1 for discs given beforehand).
    ox, oy : (M,) float64
        Origin of each disc's front: new discs go to the tangent position nearest to it.
    queue : (M,) int64
        Active discs; ``q_head`` and ``q_tail`` delimit the live part.
    streams : (S,) float64
        Radii of every class, class c in ``streams[stream_start[c]:stream_end[c]]``,
        consumed from ``stream_ptr[c]``.
    target_share, placed_area : (C,) float64
        Requested area share of each class, and the area (sum of r^2) placed so far.
    bx0, by0, cs, nx, ny, head, nxt, who, n_entries
        The cell grid (origin, cell size, cells, linked entries).
    stamp : (M,) int64
        Scratch for de-duplicating neighbours.
    dist, gx0, gy0, gh
        Distance from a point to the domain boundary, sampled on a regular grid.
    domain_tol, overlap_tol : float
        How far a disc may cross the boundary, and overlap another disc (m).
    excess : float
        A class above ``(1 + excess)`` times its share fills a gap at ``a`` only when nothing
        else fits there and ``a`` has already been put back in the queue ``max_defer``
        times (``defer`` counts it per disc; the queue needs room for the re-queues).
    hard_excess : float
        A class above ``(1 + hard_excess)`` times its share is never used.
    max_depth : float
        New discs only go where their centre is at most this far inside the domain (m).

    Returns
    -------
    tuple
        ``(n, q_head, q_tail, nxt, who, n_entries)`` after the front has closed.
    """
    n_classes = target_share.shape[0]
    order = np.empty(n_classes, np.int64)
    deficit = np.empty(n_classes)
    capacity = x.shape[0]
    box_x1 = bx0 + nx * cs
    box_y1 = by0 + ny * cs
    query = 0
    stamp[:] = -1
    nbuf = np.empty(8192, np.int64)
    while q_head < q_tail and n < capacity:
        a = queue[q_head]
        while n < capacity:
            total = 0.0
            for c in range(n_classes):
                total += placed_area[c]
            for c in range(n_classes):  # relative shortfall of each class
                deficit[c] = 1.0 - placed_area[c] / (target_share[c] * total + 1e-300)
                order[c] = c
            for c in range(n_classes):  # selection sort, largest deficit first
                best = c
                for d in range(c + 1, n_classes):
                    if deficit[order[d]] > deficit[order[best]]:
                        best = d
                tmp = order[c]
                order[c] = order[best]
                order[best] = tmp
            placed = False
            deferred = False
            for sweep in range(2):
                for oc in range(n_classes):
                    c = order[oc]
                    if stream_ptr[c] >= stream_end[c]:
                        continue
                    over = placed_area[c] > (1.0 + excess) * target_share[c] * total
                    if over != (sweep == 1):
                        continue
                    if over and placed_area[c] > (1.0 + hard_excess) * target_share[c] * total:
                        continue
                    rr = streams[stream_ptr[c]]
                    query += 1
                    found, px, py = _best_position(a, rr, x, y, r, ox[a], oy[a], bx0, by0, cs,
                                                   nx, ny, head, nxt, who, stamp, query, dist,
                                                   gx0, gy0, gh, domain_tol, overlap_tol,
                                                   box_x1, box_y1, nbuf, max_depth)
                    if not found:
                        continue
                    if sweep == 1 and defer[a] < max_defer and q_tail < queue.shape[0]:
                        defer[a] += 1
                        queue[q_tail] = a
                        q_tail += 1
                        deferred = True
                        break
                    x[n] = px
                    y[n] = py
                    r[n] = rr
                    klass[n] = c
                    ox[n] = ox[a]
                    oy[n] = oy[a]
                    nxt, who, n_entries = grid_insert(n, x, y, r, bx0, by0, cs, nx, ny, head,
                                                      nxt, who, n_entries)
                    if q_tail < queue.shape[0]:
                        queue[q_tail] = n
                        q_tail += 1
                    placed_area[c] += rr * rr
                    stream_ptr[c] += 1
                    n += 1
                    placed = True
                    break
                if placed or deferred:
                    break
            if deferred:
                break
            if not placed:
                break
        q_head += 1
    return n, q_head, q_tail, nxt, who, n_entries


@njit(cache=True)
def _build_grid(x, y, r, pad, bx0, by0, cs, nx, ny):  # pragma: no cover
    head = -np.ones(nx * ny, np.int64)
    cap = max(16, 4 * x.shape[0])
    nxt = np.empty(cap, np.int64)
    who = np.empty(cap, np.int64)
    n_entries = 0
    rp = r + pad
    for k in range(x.shape[0]):
        nxt, who, n_entries = grid_insert(k, x, y, rp, bx0, by0, cs, nx, ny, head, nxt, who,
                                          n_entries)
    return head, nxt, who


@njit(cache=True)
def contact_pairs(x, y, r, factor, bx0, by0, cs, nx, ny):  # pragma: no cover
    """All pairs i < j with centre distance below ``factor * (r_i + r_j)``.

    Returns ``(i, j, gap)`` arrays, gap = distance - (r_i + r_j) (negative for overlap).
    """
    n = x.shape[0]
    pad = (factor - 1.0) * r
    head, nxt, who = _build_grid(x, y, r, pad, bx0, by0, cs, nx, ny)
    stamp = -np.ones(n, np.int64)
    cap = max(16, 4 * n)
    pi = np.empty(cap, np.int64)
    pj = np.empty(cap, np.int64)
    pg = np.empty(cap)
    m = 0
    for a in range(n):
        ra = r[a] * factor
        i0 = max(int((x[a] - ra - bx0) / cs), 0)
        i1 = min(int((x[a] + ra - bx0) / cs), nx - 1)
        j0 = max(int((y[a] - ra - by0) / cs), 0)
        j1 = min(int((y[a] + ra - by0) / cs), ny - 1)
        for j in range(j0, j1 + 1):
            for i in range(i0, i1 + 1):
                e = head[j * nx + i]
                while e >= 0:
                    b = who[e]
                    e = nxt[e]
                    if b <= a or stamp[b] == a:
                        continue
                    stamp[b] = a
                    dx = x[b] - x[a]
                    dy = y[b] - y[a]
                    lim = factor * (r[a] + r[b])
                    d2 = dx * dx + dy * dy
                    if d2 < lim * lim:
                        if m == pi.shape[0]:
                            pi = np.concatenate((pi, np.empty(m, np.int64)))
                            pj = np.concatenate((pj, np.empty(m, np.int64)))
                            pg = np.concatenate((pg, np.empty(m)))
                        pi[m] = a
                        pj[m] = b
                        pg[m] = np.sqrt(d2) - r[a] - r[b]
                        m += 1
    return pi[:m], pj[:m], pg[:m]


@njit(cache=True)
def surface_gaps(qx, qy, x, y, r, reach, bx0, by0, cs, nx, ny):  # pragma: no cover
    """Distance from each query point to the nearest disc surface, capped at ``reach``.

    Negative inside a disc.  Used to find regions the front has not reached.  Discs are
    registered by their own bounding box; a query scans the cells within ``reach``.
    """
    head, nxt, who = _build_grid(x, y, r, np.zeros(x.shape[0]), bx0, by0, cs, nx, ny)
    out = np.empty(qx.shape[0])
    for q in range(qx.shape[0]):
        best = reach
        i0 = max(int((qx[q] - reach - bx0) / cs), 0)
        i1 = min(int((qx[q] + reach - bx0) / cs), nx - 1)
        j0 = max(int((qy[q] - reach - by0) / cs), 0)
        j1 = min(int((qy[q] + reach - by0) / cs), ny - 1)
        for j in range(j0, j1 + 1):
            for i in range(i0, i1 + 1):
                e = head[j * nx + i]
                while e >= 0:
                    k = who[e]
                    e = nxt[e]
                    g = np.sqrt((qx[q] - x[k]) ** 2 + (qy[q] - y[k]) ** 2) - r[k]
                    if g < best:
                        best = g
        out[q] = best
    return out


@njit(cache=True)
def union_moments(x, y, r, h):  # pragma: no cover
    """Volume moments of the union of spheres whose centres lie in the plane z = 0.

    Over a square grid of spacing ``h`` in the plane, the union's thickness at a point is
    ``2 max_i sqrt(r_i^2 - d_i^2)``; overlapping spheres are counted once.  Coordinates
    are taken relative to the first centre to keep the second moment accurate.

    Returns
    -------
    tuple of float
        ``(V, Sx, Sy, S2)``: volume, first moments and the polar second moment
        ``integral (x^2 + y^2) dV``, all relative to the first centre ``(x[0], y[0])``.
    """
    xr = x - x[0]
    yr = y - y[0]
    x0 = np.min(xr - r)
    y0 = np.min(yr - r)
    nx = int(np.ceil((np.max(xr + r) - x0) / h)) + 1
    ny = int(np.ceil((np.max(yr + r) - y0) / h)) + 1
    half = np.zeros((ny, nx))
    for k in range(x.shape[0]):
        i0 = max(int((xr[k] - r[k] - x0) / h), 0)
        i1 = min(int((xr[k] + r[k] - x0) / h) + 1, nx - 1)
        j0 = max(int((yr[k] - r[k] - y0) / h), 0)
        j1 = min(int((yr[k] + r[k] - y0) / h) + 1, ny - 1)
        for j in range(j0, j1 + 1):
            py = y0 + (j + 0.5) * h - yr[k]
            for i in range(i0, i1 + 1):
                px = x0 + (i + 0.5) * h - xr[k]
                t = r[k] * r[k] - px * px - py * py
                if t > 0.0:
                    t = np.sqrt(t)
                    if t > half[j, i]:
                        half[j, i] = t
    vol = 0.0
    sx = 0.0
    sy = 0.0
    s2 = 0.0
    da = h * h
    for j in range(ny):
        py = y0 + (j + 0.5) * h
        for i in range(nx):
            if half[j, i] > 0.0:
                px = x0 + (i + 0.5) * h
                dv = 2.0 * half[j, i] * da
                vol += dv
                sx += px * dv
                sy += py * dv
                s2 += (px * px + py * py) * dv
    return vol, sx, sy, s2
