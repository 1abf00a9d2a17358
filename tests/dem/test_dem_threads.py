"""The step kernels give the same bits on one thread and on two, in every array of a run.

A lattice disc with rigid clusters is loaded fast enough that hundreds of bonds break, contacts
open and close and the neighbour list is rebuilt several times; it is stepped with the one-thread
kernel and with the parallel kernel on one and on two threads, and every array the run keeps
(particles, clusters, interactions with their blocks, bonds, scalars) must be equal bit for bit.
"""

import numba
import numpy as np
import pytest

from ctdem.config import validate_config
from ctdem.dem.driver import prepare
from ctdem.dem.layout import PRM_PARALLEL
from ctdem.dem.scene import materials_from_config
from ctdem.dem.state import block_count
from ctdem.dem.synthetic import lattice_disc

STEPS = 2500


def _run(threads, parallel):
    numba.set_num_threads(threads)
    cfg = validate_config({"dem": {"control": "velocity", "velocity_m_s": 0.5,
                                   "parallel_min_particles": 0}})
    scene = lattice_disc(0.05, 0.5e-3, materials_from_config(cfg["material"]), jitter=0.02,
                         clusters=12, seed=5)
    state = prepare(scene, cfg)
    state.prm[PRM_PARALLEL] = float(parallel)
    state.run(STEPS)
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
