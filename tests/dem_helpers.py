"""Scenes built from arrays for the DEM tests (no specimen file needed)."""

import math

import numpy as np

from ctdem.config import defaults
from ctdem.dem.layout import PRM_DAMPING, PRM_YADE_COMPAT, SC_DT
from ctdem.dem.scene import build_scene, materials_from_config
from ctdem.dem.state import SimState


def materials(**overrides):
    """Materials of the default config with some ``material`` keys replaced."""
    material = defaults()["material"]
    material.update(overrides)
    return materials_from_config(material)


def make_state(scene, dt, damping=0.0, tolerance=1.0 + 1e-9, skin=None, yade_compat=False):
    """A SimState with a fixed dt, damping and no loading control."""
    skin = 0.2 * float(np.mean(scene.r[scene.kind < 2])) if skin is None else skin
    state = SimState(scene, bond_tolerance=tolerance, skin=skin)
    state.sc[SC_DT] = dt
    state.prm[PRM_DAMPING] = damping
    state.prm[PRM_YADE_COMPAT] = float(yade_compat)
    return state


def two_spheres(r1=1e-3, r2=1e-3, gap=0.0, **mat):
    """Two matrix spheres on the x axis, touching (gap = 0) and bonded."""
    return build_scene([0.0, r1 + r2 + gap], [0.0, 0.0], [r1, r2], materials=materials(**mat))


def hex_lattice(nx, ny, r=1e-3, jitter=0.0, seed=0, **mat):
    """A small bonded hexagonal patch of touching spheres."""
    xs, ys = [], []
    for row in range(ny):
        for col in range(nx):
            xs.append(2 * r * col + (r if row % 2 else 0.0))
            ys.append(math.sqrt(3) * r * row)
    rng = np.random.default_rng(seed)
    radii = np.full(len(xs), r) * (1 + jitter * rng.uniform(-1, 1, len(xs)))
    return build_scene(np.array(xs), np.array(ys), radii, materials=materials(**mat))


def total_energy(state):
    """Elastic + kinetic energy (the ledger's state terms)."""
    from ctdem.dem.energy import ledger

    w = ledger(state)["whole"]
    return w["elastic_normal"] + w["elastic_shear"] + w["kinetic"]
