"""One thread and two: the same bits in every array of a run, and the faster kernel chosen.

A lattice disc with rigid clusters is loaded fast enough that hundreds of bonds break, contacts
open and close and the neighbour list is rebuilt several times; it is stepped with the one-thread
kernel and with the parallel kernel on one and on two threads, and every array the run keeps
(particles, clusters, interactions with their blocks, bonds, scalars) must be equal bit for bit.
The kernel choice (:class:`ctdem.dem.state.KernelChoice`) is driven by a fake clock.
"""

import numba
import numpy as np
import pytest

from ctdem.config import validate_config
from ctdem.dem.driver import prepare
from ctdem.dem.layout import PRM_PARALLEL
from ctdem.dem.scene import materials_from_config
from ctdem.dem.state import FIRST_TRIAL_S, TRIAL_EVERY_S, KernelChoice, block_count
from ctdem.dem.synthetic import lattice_disc

STEPS = 3000


def _run(threads, parallel):
    numba.set_num_threads(threads)
    cfg = validate_config({"dem": {"control": "velocity", "velocity_m_s": 1.0,
                                   "parallel_min_particles": 0}})
    scene = lattice_disc(0.075, 0.5e-3, materials_from_config(cfg["material"]), jitter=0.02,
                         clusters=12, seed=5)
    state = prepare(scene, cfg)
    state.prm[PRM_PARALLEL] = float(parallel)
    state.kernel_choice = KernelChoice("parallel")
    state.run(STEPS)
    assert state.kernel_choice.steps[parallel] == STEPS
    arrays = {"sc": state.sc, "isc": state.isc}
    for group in ("p", "c", "inter", "bonds"):
        for name, arr in getattr(state, group).items():
            arrays[f"{group}/{name}"] = arr.copy()
    return arrays, state


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="Numba has one thread here")
def test_every_array_equal_for_one_and_two_threads():
    before = numba.get_num_threads()
    try:
        serial, state = _run(1, parallel=False)
        one, _ = _run(1, parallel=True)
        two, _ = _run(2, parallel=True)
    finally:
        numba.set_num_threads(before)
    # the run exercised what could part the bits: blocks with crossing interactions, breaks,
    # rebuilds of the list and clusters
    assert state.nchunk == block_count(state.scene.n) >= 2
    assert state.inter["x_k"].size > 0
    assert np.count_nonzero(state.bonds["break_mode"]) > 100
    assert state.n_rebuilds >= 3 and state.scene.n_clusters == 12
    assert serial.keys() == one.keys() == two.keys()
    for name, arr in serial.items():
        assert np.array_equal(arr, one[name]), name
        assert np.array_equal(arr, two[name]), name


class _Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


def _call(choice, clock, allowed, s_per_step, steps=100):
    """One kernel call as SimState.advance makes it; returns the kernel it ran."""
    parallel = choice.pick(allowed)
    clock.t += s_per_step[parallel] * steps
    choice.record(parallel, steps, s_per_step[parallel] * steps)
    return parallel


def test_kernel_choice_keeps_the_faster_kernel_and_tries_the_other_again():
    clock = _Clock()
    choice = KernelChoice("auto", clock=clock)
    busy = {True: 3e-3, False: 2e-3}  # another job on the second core: parallel is slower
    ran = [_call(choice, clock, True, busy) for _ in range(30)]
    # parallel until the first trial; serial's first call may compile it (not timed), so the
    # trial goes on to the next call, which is timed, faster, and kept
    first = int(FIRST_TRIAL_S / 0.3) + 1
    assert ran[:first] == [True] * first and ran[first:first + 2] == [False, False]
    assert not any(ran[first:]) and choice.parallel is False
    # the machine quiets down: the next trial of the parallel kernel finds it faster
    idle = {True: 1.2e-3, False: 2e-3}
    ran = [_call(choice, clock, True, idle) for _ in range(int(TRIAL_EVERY_S / 0.2) + 5)]
    assert ran[-1] is True and choice.parallel is True
    assert choice.steps[True] > 0 and choice.steps[False] > 0


def test_kernel_choice_runs_serial_where_parallel_is_not_allowed():
    clock = _Clock()
    for mode in ("auto", "parallel"):
        choice = KernelChoice(mode, clock=clock)
        assert not any(_call(choice, clock, False, {True: 1e-3, False: 2e-3})
                       for _ in range(300))
    forced = KernelChoice("parallel", clock=clock)
    assert all(_call(forced, clock, True, {True: 3e-3, False: 1e-3}) for _ in range(300))
