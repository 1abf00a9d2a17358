"""Energy with rigid clusters and with bonds that start with a gap.

Clusters are energy-neutral: an undamped bonded lattice with clusters conserves
elastic + kinetic energy to round-off, whatever the cluster mass and inertia.  A bond
made across a gap (``u0 < 0``) holds ``|Fs|^2 / (2 ks alpha)`` in its shear spring,
``alpha = (ri + rj) / |d|``: YADE's shear increment scales the relative translation by
alpha and the spins by the radii, while the force acts with arms ``r - un/2``, and for
equal radii ``alpha (r - un/2) = r``.  Booking ``|Fs|^2 / 2 ks`` there left a residual
of about 1 % of W on CT discs, whose cluster surfaces are bonded to the matrix across
gaps.
"""

import math

import numpy as np
import pytest

from ctdem.codes import KIND_FREE, KIND_MEMBER, KIND_TOP
from ctdem.dem import loading
from ctdem.dem.energy import ledger
from ctdem.dem.layout import SC_DT
from ctdem.dem.scene import build_scene
from ctdem.dem.synthetic import lattice_disc
from ctdem.dem.timestep import critical_dt
from dem_helpers import make_state, materials, total_energy

R = 1e-3


def _lattice(nx, ny, gap=0.0, clusters=(), cluster_mass=None, cluster_inertia=None):
    """Hexagonal lattice of equal spheres at spacing ``2 R (1 + gap)``, some in clusters."""
    s = 2 * R * (1 + gap)
    xs, ys = [], []
    for row in range(ny):
        for col in range(nx):
            xs.append(s * col + (0.5 * s if row % 2 else 0.0))
            ys.append(0.5 * math.sqrt(3) * s * row)
    n = len(xs)
    cluster = np.full(n, -1)
    for c, members in enumerate(clusters):
        cluster[list(members)] = c
    phase = np.where(cluster >= 0, 2, 1)
    scene = build_scene(np.array(xs), np.array(ys), np.full(n, R), phase, cluster,
                        materials=materials())
    if cluster_mass is not None:  # another mass rule: any consistent body conserves energy
        scene = build_scene(np.array(xs), np.array(ys), np.full(n, R), phase, cluster,
                            materials=materials(), cluster_mass=scene.cl_m * cluster_mass,
                            cluster_inertia=scene.cl_inertia * cluster_inertia,
                            cluster_x=scene.cl_x, cluster_y=scene.cl_y)
    return scene


# lattice indices (5 x 4): a triangle, a pair, a line of three
CLUSTERS = ((1, 2, 7), (13, 14), (15, 16, 17))


def _kicked(scene, gap, seed=3):
    state = make_state(scene, dt=1.0, damping=0.0, tolerance=1.0 + gap + 0.05)
    dt = 0.3 * critical_dt(scene, state.inter, state.p["x"], state.p["y"], include_kr=False)
    state.sc[SC_DT] = dt
    rng = np.random.default_rng(seed)
    free = scene.kind == KIND_FREE
    p, c = state.p, state.c
    p["vx"][free] = rng.normal(0, 1e-4, free.sum())
    p["vy"][free] = rng.normal(0, 1e-4, free.sum())
    p["w"][free] = rng.normal(0, 0.1, free.sum())
    nc = scene.n_clusters
    c["cvx"][:] = rng.normal(0, 1e-4, nc)
    c["cvy"][:] = rng.normal(0, 1e-4, nc)
    c["cw"][:] = rng.normal(0, 0.1, nc)
    for p_ in np.flatnonzero(scene.kind == KIND_MEMBER):  # members move with their cluster
        k = scene.cluster[p_]
        p["vx"][p_] = c["cvx"][k] - c["cw"][k] * (p["y"][p_] - c["cy"][k])
        p["vy"][p_] = c["cvy"][k] + c["cw"][k] * (p["x"][p_] - c["cx"][k])
        p["w"][p_] = c["cw"][k]
    return state


def _plain_total(state):
    """Elastic + kinetic with the shear energy booked as |Fs|^2 / 2 ks (the old ledger)."""
    it = state.inter
    real = it["state"] == 1
    es = 0.5 * np.sum((it["fsx"][real] ** 2 + it["fsy"][real] ** 2) / it["ks"][real])
    w = ledger(state)["whole"]
    return w["elastic_normal"] + es + w["kinetic"]


def _worst_drift(state, blocks=40, steps=500, plain=False):
    energy = _plain_total if plain else total_energy
    state.run(1)
    e0 = energy(state)
    worst = 0.0
    for _ in range(blocks):
        state.run(steps)
        worst = max(worst, abs(energy(state) / e0 - 1))
    return worst


@pytest.mark.parametrize("mass, inertia", [(None, None), (0.8, 0.6), (1.3, 2.0)])
def test_undamped_lattice_with_clusters_conserves_energy(mass, inertia):
    scene = _lattice(5, 4, clusters=CLUSTERS, cluster_mass=mass, cluster_inertia=inertia)
    assert scene.n_clusters == 3
    state = _kicked(scene, gap=0.0)
    # members of a cluster are not bonded together (5 neighbour pairs), only to the others
    assert state.bonds["i"].size == 43 - 5
    assert _worst_drift(state) < 1e-6
    assert int(np.sum(state.bonds["break_mode"] != 0)) == 0
    assert np.any(state.c["cth"] != 0)


@pytest.mark.parametrize("clusters", [(), CLUSTERS])
def test_bonds_across_a_gap_hold_fs2_over_2_ks_alpha(clusters):
    gap = 0.1
    scene = _lattice(5, 4, gap=gap, clusters=clusters)
    state = _kicked(scene, gap=gap)
    assert np.all(state.bonds["u0"] < -0.19 * R)
    assert _worst_drift(state) < 1e-6
    # |Fs|^2 / 2 ks misses (1/alpha - 1) = 10 % of the shear energy: it drifts by percents
    state = _kicked(scene, gap=gap)
    assert _worst_drift(state, plain=True) > 1e-3


def test_loaded_disc_with_clusters_and_gaps_closes_the_ledger():
    mats = materials(matrix_T_MPa=1e4, itz_T_MPa=1e4, matrix_C_MPa=1e4, itz_C_MPa=1e4)
    disc = lattice_disc(20 * R, R, mats, jitter=0.0, clusters=4, seed=2)
    spec = disc.kind < KIND_TOP
    gap = 0.08
    r = np.where(spec, disc.r / (1 + gap), disc.r)  # every specimen bond starts with a gap
    y = disc.y.copy()
    y[disc.top] -= R - R / (1 + gap)  # the rods keep touching their spheres
    y[disc.bottom] += R - R / (1 + gap)
    scene = build_scene(disc.x, y, r, disc.phase, disc.cluster, materials=mats,
                        top=disc.top, bottom=disc.bottom, cmod_left=disc.cmod_left,
                        cmod_right=disc.cmod_right, diameter_m=disc.diameter_m)
    state = make_state(scene, dt=1.0, damping=0.08, tolerance=1.0 + gap + 0.02)
    state.sc[SC_DT] = 0.5 * critical_dt(scene, state.inter, state.p["x"], state.p["y"],
                                    include_kr=False)
    loading.configure(state, {"control": "velocity", "velocity_m_s": 0.05,
                              "cmod_rate_m_s": 0.0, "cmod_gain_per_s": 0.0,
                              "servo_max_velocity_m_s": 0.0})
    gapped = state.bonds["u0"] < -0.1 * gap * R
    assert gapped.mean() > 0.9
    state.run(20000)
    w = ledger(state)["whole"]
    assert int(np.sum(state.bonds["break_mode"] != 0)) == 0
    assert w["elastic_shear"] > 0.05 * w["W"]
    assert abs(w["residual"]) < 1e-3 * w["W"]
