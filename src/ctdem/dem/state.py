"""The mutable state of a simulation and the call into the step kernel.

Everything a run needs to continue bit for bit lives in :class:`SimState`: the
particle and cluster arrays, the interaction list, the bond table, the scalars
``sc`` (time, dt, top speed, cumulative energies) and ``isc`` (step), whose slots
:mod:`ctdem.dem.layout` names, as it does those of the parameters ``prm``.  A
checkpoint (:mod:`ctdem.dem.checkpoint`) is a dump of these arrays.
"""

from __future__ import annotations

import logging
import math
import time

import numpy as np

from ctdem.codes import KIND_MEMBER
from ctdem.dem import contacts
from ctdem.dem._kernels_step import advance as _advance_serial
from ctdem.dem._kernels_step import advance_parallel as _advance_parallel
from ctdem.dem.layout import (
    ISC_STEP,
    N_ACC,
    N_CL,
    N_ISC,
    N_PRM,
    N_SC,
    PRM_BAND_HALF,
    PRM_PARALLEL,
    PRM_SKIN_HALF2,
    SC_DT,
    SC_T,
)

__all__ = ["SimState", "KernelChoice", "NCHUNK", "BLOCK_PARTICLES", "block_count",
           "LOCAL_UPDATE_MIN_PARTICLES", "LOCAL_UPDATE_MAX_MOVED", "LOCAL_UPDATE_MAX_GROWTH"]

log = logging.getLogger(__name__)

#: most blocks of particles the step kernels work on (:mod:`ctdem.dem._kernels_law`)
NCHUNK = 16
#: scenes of fewer particles are one block; larger ones have blocks of at least half this
BLOCK_PARTICLES = 4096


def block_count(n: int) -> int:
    """Blocks of a scene of ``n`` particles: 1, or a power of two from 2 to :data:`NCHUNK`.

    One block below :data:`BLOCK_PARTICLES` (these scenes run the serial kernels:
    ``dem.parallel_min_particles``); above, a power of two, so that 2, 4, 8 or 16 threads get
    equal shares, of blocks of 4096 to 8191 particles (2048 to 8191 under 16,384 particles,
    more above 131,071).  An interaction whose bodies lie in two blocks costs about one more
    evaluation, and each block a few calls per step, so blocks are as large as the threads
    allow (one thread: 64 blocks at 170k particles 1.08x slower than 8; 2 blocks at 1k
    particles 1.05x slower than one).  The energy sums follow block order: the count depends
    on the scene only, never on the threads, so neither do the bits.
    """
    if n < BLOCK_PARTICLES:
        return 1
    count = 2
    while count < NCHUNK and n >= 2 * count * BLOCK_PARTICLES:
        count *= 2
    return count


#: scenes of fewer particles always search the whole disc again: their searches are cheap
#: (a full search of 170k polydisperse spheres takes about 1 s, of 20k 0.05 s) and their
#: bits stay those of the full search
LOCAL_UPDATE_MIN_PARTICLES = 40000
#: list updates are local while no more distinct particles than this have moved past half the
#: skin since the last full search (each costs a test against every particle)
LOCAL_UPDATE_MAX_MOVED = 256
#: and while the list holds at most this fraction more rows than after the last full rebuild
#: (a local update keeps the candidates that have since moved apart)
LOCAL_UPDATE_MAX_GROWTH = 0.05

#: wall seconds between trials of the step kernel not in use (:class:`KernelChoice`)
TRIAL_EVERY_S = 20.0
#: the first trial comes after this many wall seconds (a machine busy from the start)
FIRST_TRIAL_S = 2.0
#: kernel calls shorter than this (wall s) are not timed: too short to compare
MIN_TIMED_S = 0.02


class KernelChoice:
    """Which step kernel each call runs: the parallel one while it is the faster, as measured.

    Both kernels give the same bits, so the choice changes the speed only.  On an idle
    machine two threads beat one from ``dem.parallel_min_particles`` up (BENCHMARKS.md
    ## solver); while another job holds the second core, each of the parallel kernel's two
    joins per step waits for a descheduled thread, and the step is slower than on one thread
    (1.6x slower at 20k particles with one other busy process on the 2-core VM).  In mode
    ``"auto"`` the wall time per step of every call is kept, the kernel not in use runs one
    call every :data:`TRIAL_EVERY_S` (the first after :data:`FIRST_TRIAL_S`), and the faster of
    the two is used until the next trial; the first call of each kernel (which may compile it)
    and calls under :data:`MIN_TIMED_S` are not timed.  Mode ``"parallel"`` always runs the
    parallel kernel where it is allowed (tests, ``solver_throughput.py --kernels parallel``).

    Parameters
    ----------
    mode : {"auto", "parallel"}
    clock : callable
        Wall clock in s (tests pass their own).
    """

    def __init__(self, mode="auto", clock=time.monotonic):
        self.mode = mode
        self.clock = clock
        self.parallel = True  # the kernel in use where parallel is allowed
        self.per_step_s = {True: None, False: None}  # wall s per step of the last timed call
        self.seen = {True: False, False: False}
        self.steps = {True: 0, False: 0}  # steps run by each kernel
        self.next_trial = None
        self.trial = False

    def pick(self, allowed: bool) -> bool:
        """Whether the next call runs the parallel kernel (``allowed``: the scene's flag)."""
        if not allowed:
            return False
        if self.mode == "parallel":
            return True
        now = self.clock()
        if self.next_trial is None:
            self.next_trial = now + FIRST_TRIAL_S
        self.trial = now >= self.next_trial
        if self.trial:
            self.next_trial = now + TRIAL_EVERY_S
            return not self.parallel
        return self.parallel

    def record(self, parallel: bool, steps: int, seconds: float) -> None:
        """Book a call of ``steps`` steps that took ``seconds`` (wall) on the given kernel."""
        self.steps[parallel] += steps
        if self.mode != "auto" or steps <= 0:
            return
        if not self.seen[parallel] or seconds < MIN_TIMED_S:
            self.seen[parallel] = True
            if self.trial:  # nothing learnt: try again at the next call
                self.next_trial = self.clock()
            return
        self.per_step_s[parallel] = seconds / steps
        other = self.per_step_s[not parallel]
        if self.trial and other is not None:
            self.parallel = parallel if self.per_step_s[parallel] < other else not parallel


PARTICLE_FIELDS = ("x", "y", "th", "vx", "vy", "w", "fx", "fy", "tq", "xref", "yref")
CLUSTER_FIELDS = ("cx", "cy", "cth", "cvx", "cvy", "cw")


class SimState:
    """Arrays of a running simulation.

    Parameters
    ----------
    scene : Scene
    bond_tolerance : float
        ``f`` of the bonding rule ``|d| <= f (ri + rj)``.
    skin : float
        Neighbour-list skin in m.
    local_update_min_particles : int or None
        From this many particles up, a list update for at most :data:`LOCAL_UPDATE_MAX_MOVED`
        moved particles is local (:meth:`update_list`); None - always a full rebuild.
    """

    def __init__(self, scene, bond_tolerance=1.0, skin=1e-4,
                 local_update_min_particles=LOCAL_UPDATE_MIN_PARTICLES):
        self.scene = scene
        n = scene.n
        self.skin = float(skin)
        self.local_min = math.inf if local_update_min_particles is None \
            else int(local_update_min_particles)
        self.n_local_updates = 0
        self.p = {name: np.zeros(n) for name in PARTICLE_FIELDS}
        self.p["x"][:] = scene.x
        self.p["y"][:] = scene.y
        self.c = {name: np.zeros(scene.n_clusters) for name in CLUSTER_FIELDS}
        self.c["cx"][:] = scene.cl_x
        self.c["cy"][:] = scene.cl_y
        members = np.flatnonzero(scene.kind == KIND_MEMBER)
        order = members[np.argsort(scene.cluster[members], kind="stable")]
        self.m_list = np.ascontiguousarray(order, dtype=np.int64)
        counts = np.bincount(scene.cluster[order], minlength=scene.n_clusters)
        self.m_start = np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)
        self.lx = np.zeros(n)
        self.ly = np.zeros(n)
        if scene.n_clusters:
            self.lx[order] = scene.x[order] - scene.cl_x[scene.cluster[order]]
            self.ly[order] = scene.y[order] - scene.cl_y[scene.cluster[order]]
        self.bonds = contacts.make_bonds(scene, scene.x, scene.y, bond_tolerance)
        self.inter = contacts.initial_interactions(scene, scene.x, scene.y, self.bonds)
        self.sc = np.zeros(N_SC)
        self.isc = np.zeros(N_ISC, dtype=np.int64)
        self.prm = np.zeros(N_PRM)
        self.prm[PRM_BAND_HALF] = math.inf
        self.nchunk = block_count(n)
        # rows 0 .. nchunk-1: the blocks' own sums; nchunk ..: their crossing interactions'
        self.acc = np.zeros((2 * self.nchunk, N_ACC))
        self.cl_out = np.zeros(N_CL)
        self.bearing_zone_bonds = 0  # bonds strengthened (ctdem.dem.bearing.strengthen)
        self.kernel_choice = KernelChoice()
        self.rebuild()

    # -- neighbour list -------------------------------------------------------------------
    def rebuild(self):
        """Rebuild the interaction list at the current positions; reset the displacement ref."""
        self.inter = contacts.rebuild(self.scene, self.p["x"], self.p["y"], self.inter, self.skin)
        self.index_blocks()
        self.p["xref"][:] = self.p["x"]
        self.p["yref"][:] = self.p["y"]
        self.prm[PRM_SKIN_HALF2] = (0.5 * self.skin) ** 2
        self.n_rebuilds = getattr(self, "n_rebuilds", 0) + 1
        self.rows_at_rebuild = self.inter["i"].size
        self.local_moved = np.zeros(self.scene.n, dtype=bool)

    def update_list(self):
        """Update the list after a particle has moved more than half the skin.

        In a scene of at least ``local_update_min_particles``, while no more than
        :data:`LOCAL_UPDATE_MAX_MOVED` distinct particles have moved that far since the last
        full rebuild and the list has not grown by :data:`LOCAL_UPDATE_MAX_GROWTH`, only the
        moved particles' references are reset and their pairs added (``contacts.add_pairs``:
        a rattling fine would otherwise set off a full search every few dozen steps); else
        :meth:`rebuild` (a disc deforming as a whole soon moves many).
        """
        if self.scene.n < self.local_min:
            self.rebuild()
            return
        p = self.p
        moved = contacts.moved_past(p["x"], p["y"], p["xref"], p["yref"], self.skin)
        self.local_moved[moved] = True
        if (np.count_nonzero(self.local_moved) > LOCAL_UPDATE_MAX_MOVED
                or self.inter["i"].size > (1.0 + LOCAL_UPDATE_MAX_GROWTH) * self.rows_at_rebuild):
            self.rebuild()
            return
        p["xref"][moved] = p["x"][moved]
        p["yref"][moved] = p["y"][moved]
        merged = contacts.add_pairs(self.scene, self.inter, moved, p["xref"], p["yref"],
                                    self.skin)
        if merged is not None:
            self.inter = merged
            self.index_blocks()
        self.n_local_updates += 1

    def index_blocks(self):
        """(Re)make the blocks of the interaction list (after a rebuild or a checkpoint load)."""
        contacts.index_blocks(self.inter, self.scene.n, self.nchunk)

    # -- stepping -------------------------------------------------------------------------
    @property
    def step(self) -> int:
        """Steps done."""
        return int(self.isc[ISC_STEP])

    @property
    def t(self) -> float:
        """Simulated time in s."""
        return float(self.sc[SC_T])

    @property
    def dt(self) -> float:
        """Current time step in s."""
        return float(self.sc[SC_DT])

    def advance(self, nsteps: int) -> tuple[int, bool]:
        """Run up to ``nsteps`` steps; return (steps done, whether the list was rebuilt).

        The parallel kernel runs where ``prm[PRM_PARALLEL]`` allows it and
        :attr:`kernel_choice` picks it (:class:`KernelChoice`).
        """
        p, c, it, s = self.p, self.c, self.inter, self.scene
        parallel = self.kernel_choice.pick(self.prm[PRM_PARALLEL] != 0.0)
        kernel = _advance_parallel if parallel else _advance_serial
        start = time.perf_counter()
        done, flag = kernel(
            int(nsteps), self.sc, self.isc, self.prm, self.acc, self.cl_out,
            it["i"], it["j"], it["state"], it["bond"], it["u0"], it["kn"], it["ks"],
            it["tanphi"], it["an"], it["as_"], it["fn"], it["fsx"], it["fsy"], it["cnx"],
            it["cny"], it["p_first"], it["x_start"], it["x_k"], it["x_slot"],
            it["in_start"], it["in_end"], it["out_fx"], it["out_fy"], it["out_tq"], it["in_fx"],
            it["in_fy"], it["in_tq"],
            self.bonds["break_step"], self.bonds["break_mode"],
            s.kind, p["x"], p["y"], p["th"], p["vx"], p["vy"], p["w"], s.r, s.m, s.inertia,
            p["fx"], p["fy"], p["tq"], p["xref"], p["yref"], s.cmod_left, s.cmod_right,
            self.m_start, self.m_list, self.lx, self.ly, c["cx"], c["cy"], c["cth"], c["cvx"],
            c["cvy"], c["cw"], s.cl_m, s.cl_inertia)
        self.kernel_choice.record(parallel, int(done), time.perf_counter() - start)
        if flag:
            self.update_list()
        return int(done), bool(flag)

    def run(self, nsteps: int) -> None:
        """Run exactly ``nsteps`` steps (rebuilding the list as needed)."""
        left = int(nsteps)
        while left > 0:
            done, _ = self.advance(left)
            left -= done
