"""Dense packing of discs in a domain by an advancing front (the engine behind ctdem.pack).

The domain is a distance field: for every point, the distance to the nearest boundary the
discs may not cross (a void, an aggregate outline, the outside), sampled on a regular grid
and interpolated bilinearly.  Discs given beforehand (aggregate cluster members) are
obstacles and tangency partners.  A front grows from seeds: each active disc receives new
discs tangent to itself and a neighbour, at the free position nearest to the front's origin,
until none fits (Feng, Han & Owen 2003, simplified to a first-in-first-out front).  The size
of each new disc keeps every class at its area share all along (:mod:`ctdem.pack._kernels`).
Regions the front never reached get new seeds until no gap big enough for the largest class
is left; a last pass fills the band along the walls, where the largest class does not fit.
Cost is O(N): every disc is placed once, each placement looks only at its cell neighbours.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import numpy as np

from ctdem.pack import _kernels as K
from ctdem.pack.grading import Grading

__all__ = ["Domain", "front_pack"]

log = logging.getLogger(__name__)


@dataclass
class Domain:
    """Where discs may go.

    Attributes
    ----------
    dist : (NY, NX) float64 ndarray
        Signed distance (m) from grid point (iy, ix) at ``(gx0 + ix gh, gy0 + iy gh)`` to the
        boundary: positive inside the free region.
    gx0, gy0, gh : float
        Grid origin and spacing (m).
    box : (float, float, float, float)
        ``(x0, y0, x1, y1)`` that bounds every disc (m).
    """

    dist: np.ndarray
    gx0: float
    gy0: float
    gh: float
    box: tuple

    def points(self):
        """Coordinates (m) of the grid points and their distances."""
        ny, nx = self.dist.shape
        gx = self.gx0 + self.gh * np.arange(nx)
        gy = self.gy0 + self.gh * np.arange(ny)
        px, py = np.meshgrid(gx, gy)
        return px.ravel(), py.ravel(), self.dist.ravel()


def _cell_size(streams, min_size):
    pooled = np.concatenate([s for s in streams if s.size])
    return max(float(np.quantile(2 * pooled, 0.75)), min_size)


def front_pack(domain: Domain, grading: Grading, rng: np.random.Generator, *,
               fixed_x=None, fixed_y=None, fixed_r=None, solid_fraction=0.85,
               domain_tol=0.0, overlap_tol=None, excess=0.02, hard_excess=0.04,
               edge_fill=True, edge_excess=0.045, largest_boost=0.04, max_rounds=400):
    """Fill a domain with discs of a grading.

    Parameters
    ----------
    domain : Domain
        The free region.
    grading : Grading
        Size classes and their area shares.
    rng : numpy.random.Generator
        Source of the radii (the result is deterministic for a seeded generator).
    fixed_x, fixed_y, fixed_r : (F,) array_like, optional
        Discs already in place (cluster members): obstacles and tangency partners.
    solid_fraction : float
        Expected filled fraction, to size the radius streams (more are drawn than needed).
    domain_tol : float
        How far (m) a disc may cross the domain boundary.
    overlap_tol : float, optional
        Overlap (m) tolerated between discs when testing a position, for round-off only:
        a new disc is exactly tangent to two others.  Default 1e-9 of the smallest diameter.
    excess : float
        Relative surplus of area a class may reach before it is used only to fill a gap
        no other class fits.
    hard_excess : float
        Relative surplus of area no class may pass.
    edge_fill : bool
        After the front has closed, fill the band along the walls (two diameters of the
        second largest class) with the classes that fit there, up to ``edge_excess``.
    edge_excess : float
        Relative surplus of area a class may reach in that last fill.
    largest_boost : float
        With ``edge_fill``, the front aims at a share of the largest class this much larger
        (relative), as that class is the one that cannot follow into the wall band.
    max_rounds : int
        Most seeding rounds.

    Returns
    -------
    x, y, r : (N,) ndarray
        The new discs (fixed ones not included), in the order they were placed.
    klass : (N,) int64 ndarray
        Size class of each new disc.
    """
    fx = np.ascontiguousarray(fixed_x if fixed_x is not None else [], float)
    fy = np.ascontiguousarray(fixed_y if fixed_y is not None else [], float)
    fr = np.ascontiguousarray(fixed_r if fixed_r is not None else [], float)
    if overlap_tol is None:
        overlap_tol = 1e-9 * float(grading.d_min.min())
    front = _Front(domain, grading, rng, fx, fy, fr, solid_fraction, domain_tol, overlap_tol,
                   max_rounds)
    share = np.ascontiguousarray(grading.share, float)
    # the largest class runs short along the walls, where its spheres do not fit: ask the
    # front for a little more of it, and let the edge fill make up the others
    main_share = share.copy()
    if edge_fill and share.size > 1:
        main_share[np.argmax(grading.d_max)] *= 1.0 + largest_boost
        main_share /= main_share.sum()
    placed_area = np.zeros(len(grading))
    radii_left = front.seed_rounds(front.r_big, main_share, placed_area, excess, hard_excess)
    if edge_fill and front.n > 0:
        front.fill_edge(share, placed_area, edge_excess)
    if radii_left and len(grading) > 1:
        front.fill_holes(share, placed_area)
    log.debug("front packing: %d discs in %d seeding rounds", front.n - front.n_fixed,
              front.rounds)
    sl = slice(front.n_fixed, front.n)
    return front.x[sl].copy(), front.y[sl].copy(), front.r[sl].copy(), front.klass[sl].copy()


class _Front:
    """The state of one :func:`front_pack`: the discs so far, their cell grid, the radius
    streams, the front's queue, and the steps that grow it.

    ``x, y, r, klass`` hold the fixed discs first, then the new ones (``n`` in all); the
    grid (``head, nxt, who``, cells of ``cs``) finds neighbours; ``stream_*`` are the
    classes' radius streams, drawn once from ``rng`` and consumed in order.
    """

    max_defer = 10  # how often a disc may go back into the queue

    def __init__(self, domain, grading, rng, fx, fy, fr, solid_fraction, domain_tol,
                 overlap_tol, max_rounds):
        self.domain = domain
        self.grading = grading
        self.domain_tol = domain_tol
        self.overlap_tol = overlap_tol
        self.max_rounds = max_rounds
        self.x0, self.y0, x1, y1 = domain.box
        px, py, pd = domain.points()
        free_area = np.count_nonzero(pd > 0) * domain.gh**2
        streams = grading.draw(free_area * solid_fraction, rng)
        self.n_fixed = fx.size
        self.capacity = self.n_fixed + sum(s.size for s in streams)
        self.cs = _cell_size(streams, 2 * grading.d_min.min())
        self.nx = max(int(np.ceil((x1 - self.x0) / self.cs)), 1)
        self.ny = max(int(np.ceil((y1 - self.y0) / self.cs)), 1)
        capacity = self.capacity
        self.x = np.zeros(capacity)
        self.y = np.zeros(capacity)
        self.r = np.zeros(capacity)
        self.klass = -np.ones(capacity, np.int64)
        self.ox = np.zeros(capacity)
        self.oy = np.zeros(capacity)
        self.x[:self.n_fixed], self.y[:self.n_fixed], self.r[:self.n_fixed] = fx, fy, fr
        self.head = -np.ones(self.nx * self.ny, np.int64)
        self.nxt = np.empty(max(64, 4 * capacity), np.int64)
        self.who = np.empty_like(self.nxt)
        self.n_entries = 0
        for k in range(self.n_fixed):
            self._grid_insert(k)
        self.stream_all = np.concatenate(streams)
        self.stream_end = np.cumsum([s.size for s in streams]).astype(np.int64)
        self.stream_start = (self.stream_end - [s.size for s in streams]).astype(np.int64)
        self.stream_ptr = self.stream_start.copy()
        self.queue = np.empty((self.max_defer + 2) * capacity, np.int64)
        self.defer = np.zeros(capacity, np.int64)
        self.stamp = -np.ones(capacity, np.int64)
        self.dist = np.ascontiguousarray(domain.dist, float)
        self.r_big = float(grading.d_max.max()) / 2
        inside = pd > 0
        self.gap_cs = max(self.cs, self.r_big)
        self.gnx = max(int(np.ceil((x1 - self.x0) / self.gap_cs)), 1)
        self.gny = max(int(np.ceil((y1 - self.y0) / self.gap_cs)), 1)
        self.qx, self.qy, self.qd = px[inside], py[inside], pd[inside]
        self.n = self.n_fixed
        self.rounds = 0

    def _grid_insert(self, k):
        self.nxt, self.who, self.n_entries = K.grid_insert(
            k, self.x, self.y, self.r, self.x0, self.y0, self.cs, self.nx, self.ny, self.head,
            self.nxt, self.who, self.n_entries)

    def _advance(self, q_tail, share, booked, stage_excess, stage_hard, max_defer, band):
        """Grow the front from the queue's first ``q_tail`` discs (:func:`K.advance_front`)."""
        d = self.domain
        self.n, _, _, self.nxt, self.who, self.n_entries = K.advance_front(
            self.x, self.y, self.r, self.klass, self.ox, self.oy, self.n, self.queue, 0, q_tail,
            self.stream_all, self.stream_start, self.stream_end, self.stream_ptr, share, booked,
            self.x0, self.y0, self.cs, self.nx, self.ny, self.head, self.nxt, self.who,
            self.n_entries, self.stamp, self.dist, d.gx0, d.gy0, d.gh, self.domain_tol,
            self.overlap_tol, stage_excess, stage_hard, self.defer, max_defer, band)

    def seed_rounds(self, r_seed, stage_share, booked, stage_excess, stage_hard):
        """Seed where a disc of ``r_seed`` fits and advance the front, until none fits.

        Returns False when a size class ran out of radii."""
        for _ in range(self.max_rounds):
            n = self.n
            seeds = _seeds(self.qx, self.qy, self.qd, self.x[:n], self.y[:n], self.r[:n],
                           r_seed, self.x0, self.y0, self.gap_cs, self.gnx, self.gny)
            placed = 0
            q_tail = 0
            for sx, sy, room in seeds:
                c = _next_class(stage_share, booked, self.stream_ptr, self.stream_end,
                                self.stream_all, room)
                if c < 0 or self.n >= self.capacity:
                    continue
                rr = self.stream_all[self.stream_ptr[c]]
                n = self.n
                if not _is_free(sx, sy, rr, self.x[:n], self.y[:n], self.r[:n]):
                    continue
                self.x[n], self.y[n], self.r[n], self.klass[n] = sx, sy, rr, c
                self.ox[n], self.oy[n] = sx, sy
                self._grid_insert(n)
                booked[c] += rr * rr
                self.stream_ptr[c] += 1
                self.queue[q_tail] = n
                q_tail += 1
                self.n += 1
                placed += 1
            if placed == 0:
                return True
            self.rounds += 1
            tic = time.perf_counter()
            self._advance(q_tail, stage_share, booked, stage_excess, stage_hard,
                          self.max_defer, np.inf)
            log.debug("round %d: %d seeds, %d discs, front %.2f s", self.rounds, placed,
                      self.n - self.n_fixed, time.perf_counter() - tic)
            if np.any(self.stream_ptr >= self.stream_end):
                log.warning("a size class ran out of radii; the packing may be looser than usual")
                return False
        log.warning("seeding stopped after %d rounds", self.max_rounds)
        return True

    def fill_edge(self, share, placed_area, edge_excess):
        """The front closes short of curved walls where the grading's shares stop it: fill
        that band (two diameters of the second largest class) with whatever fits."""
        d = self.domain
        sizes = np.sort(self.grading.d_max)
        band = 2.0 * float(sizes[-2] if sizes.size > 1 else sizes[-1])
        depth = np.array([K.domain_distance(self.x[k], self.y[k], self.dist, d.gx0, d.gy0, d.gh)
                          for k in range(self.n)])
        edge = np.flatnonzero(depth - self.r[:self.n] < band)
        self.queue[:edge.size] = edge
        before = self.n
        self._advance(edge.size, share, placed_area, edge_excess, edge_excess, 0, band)
        log.debug("edge fill: %d discs within %.2g mm of the walls", self.n - before, band * 1e3)

    def fill_holes(self, share, placed_area):
        """Seed the holes that still fit a disc of twice the second largest diameter.

        On a small disc the largest class cannot reach its share, the others stop at
        hard_excess and whole regions stayed empty.  They get the other classes in their own
        proportions (the largest one's share 0 and its area left out of this stage's
        bookkeeping) with no surplus allowed (else the front runs on through the interstices
        with the finest class); the grading report shows what that does to the shares.
        """
        largest = int(np.argmax(self.grading.d_max))
        r_hole = float(np.sort(self.grading.d_max)[-2])
        if r_hole < self.r_big * (1 - 1e-9):
            hole_share = share.copy()
            hole_share[largest] = 0.0
            booked = placed_area.copy()
            booked[largest] = 0.0
            self.seed_rounds(r_hole, hole_share / hole_share.sum(), booked, 0.0, 0.0)


def _is_free(px, py, pr, x, y, r):
    if x.size == 0:
        return True
    return bool(np.all((x - px) ** 2 + (y - py) ** 2 >= (r + pr) ** 2))


def _next_class(share, placed_area, ptr, end, stream, room):
    """The class with the largest area deficit whose next radius fits in ``room``."""
    total = placed_area.sum()
    order = np.argsort(-(share * total - placed_area), kind="stable")
    for c in order:
        if ptr[c] < end[c] and stream[ptr[c]] <= room:
            return int(c)
    return -1


def _seeds(qx, qy, qd, x, y, r, r_big, x0, y0, cs, nx, ny):
    """Seed points in regions no disc has reached: the deepest first, far apart.

    A point qualifies when no disc surface is within ``r_big`` (the largest radius) of it;
    its room is the smaller of that gap and its depth inside the domain.  Returns up to 64
    ``(x, y, room)``, at least 40 ``r_big`` apart, the roomiest (then deepest) first.
    """
    if x.size:
        gaps = K.surface_gaps(qx, qy, x, y, r, r_big, x0, y0, cs, nx, ny)
    else:
        gaps = np.full(qx.size, r_big)
    room = np.minimum(gaps, qd)
    ok = gaps >= r_big * (1 - 1e-9)
    if not ok.any():
        return []
    idx = np.flatnonzero(ok)
    idx = idx[np.lexsort((-qd[idx], -room[idx]))]
    chosen = []
    spacing2 = (40 * r_big) ** 2
    for k in idx:
        if room[k] <= 0:
            break
        if all((qx[k] - sx) ** 2 + (qy[k] - sy) ** 2 > spacing2 for sx, sy, _ in chosen):
            chosen.append((qx[k], qy[k], room[k]))
            if len(chosen) >= 64:
                break
    return chosen
