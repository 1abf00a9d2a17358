"""Energy: an undamped elastic lattice conserves it; damping dissipation is the ledger's."""

import numpy as np
import pytest

from ctdem.dem.energy import ledger
from ctdem.dem.layout import SC_DT
from ctdem.dem.timestep import critical_dt
from dem_helpers import hex_lattice, make_state, total_energy


def _kicked_lattice(damping, seed=1, jitter=0.0):
    # touching spheres: with u0 = 0 the torque arms r - un/2 equal the kinematic radii; with
    # initial overlaps YADE's law is not conservative (arms r - un/2, shear from r alpha)
    scene = hex_lattice(4, 4, jitter=jitter, seed=seed)
    state = make_state(scene, dt=1.0, damping=damping, tolerance=1.05)
    dt = 0.3 * critical_dt(scene, state.inter, state.p["x"], state.p["y"], include_kr=False)
    state.sc[SC_DT] = dt
    rng = np.random.default_rng(seed)
    state.p["vx"][:] = rng.normal(0, 1e-4, scene.n)
    state.p["vy"][:] = rng.normal(0, 1e-4, scene.n)
    state.p["w"][:] = rng.normal(0, 0.1, scene.n)
    return state


def test_undamped_lattice_conserves_energy_over_1e5_steps():
    state = _kicked_lattice(damping=0.0)
    assert state.bonds["i"].size >= 30
    state.run(1)
    e0 = total_energy(state)
    worst = 0.0
    for _ in range(100):
        state.run(1000)
        worst = max(worst, abs(total_energy(state) / e0 - 1))
    assert state.step == 100001
    assert worst < 1e-6
    assert int(np.sum(state.bonds["break_mode"] != 0)) == 0


def test_damping_dissipation_equals_the_ledger_term():
    state = _kicked_lattice(damping=0.08)
    state.run(1)
    e0 = total_energy(state)
    d0 = ledger(state)["whole"]["damping"]
    state.run(20000)
    w = ledger(state)["whole"]
    lost = e0 - total_energy(state)
    assert lost > 0.3 * e0  # damping took a good share
    assert (w["damping"] - d0) == pytest.approx(lost, rel=1e-5)
