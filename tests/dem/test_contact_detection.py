"""Contact detection finds exactly the pairs a test of every pair finds, on polydisperse sets."""

import numpy as np
import pytest

from ctdem.codes import KIND_BOTTOM, KIND_FREE, KIND_MEMBER, KIND_TOP
from ctdem.dem._kernels_contacts import find_pairs, pairs_of
from ctdem.dem.layout import SC_DT
from ctdem.dem.state import SimState
from dem_helpers import hex_lattice


def _every_pair(x, y, r, kind, cluster, factor, pad):
    """The O(n^2) answer: i < j within factor (ri + rj) + pad, not two loaders nor one
    cluster's members, sorted by i n + j."""
    i, j = np.triu_indices(x.size, 1)
    near = np.hypot(x[j] - x[i], y[j] - y[i]) <= factor * (r[i] + r[j]) + pad
    loaders = (kind[i] >= KIND_TOP) & (kind[j] >= KIND_TOP)
    same = (cluster[i] >= 0) & (cluster[i] == cluster[j])
    keep = near & ~loaders & ~same
    return i[keep], j[keep]


def _cloud(seed, r_min_mm=0.05, r_max_mm=6.0, n=1500):
    """Log-uniform radii (most spheres small, a few large) in a loose 2-D cloud, a few
    clusters and two loading bodies, one of them huge."""
    rng = np.random.default_rng(seed)
    r = 1e-3 * np.exp(rng.uniform(np.log(r_min_mm), np.log(r_max_mm), n))
    x, y = rng.uniform(-0.04, 0.04, (2, n))
    kind = np.full(n, KIND_FREE, dtype=np.int8)
    cluster = np.full(n, -1, dtype=np.int64)
    members = rng.choice(n - 2, 60, replace=False)
    kind[members], cluster[members] = KIND_MEMBER, np.arange(60) % 6
    kind[-2], kind[-1] = KIND_TOP, KIND_BOTTOM
    r[-2], y[-2] = 0.2, 0.24
    x[-1], y[-1] = 0.0, -0.041
    return x, y, r, kind, cluster


@pytest.mark.parametrize("r_min_mm, r_max_mm, seed", [
    (0.05, 6.0, 0),     # the paper's random mesostructure: fines to the largest grain
    (0.175, 1.0, 1),    # a sample disc's matrix
    (0.5, 0.5, 2),      # equal radii: each pair from the higher index
])
def test_find_pairs_is_the_test_of_every_pair(r_min_mm, r_max_mm, seed):
    x, y, r, kind, cluster = _cloud(seed, r_min_mm, r_max_mm)
    n = x.size
    for factor, pad in ((1.0, 2e-5), (1.1, 0.0)):
        got = find_pairs(x, y, r, kind, cluster, factor, pad)
        want = _every_pair(x, y, r, kind, cluster, factor, pad)
        assert got[0].size > n // 5  # the premise: many pairs to find
        np.testing.assert_array_equal(got[0], want[0])
        np.testing.assert_array_equal(got[1], want[1])


def test_strips_of_loader_spheres_find_their_partners_through_the_grid():
    """Bearing strips: rows of small loader spheres above and below a polydisperse disc,
    some bedded into it, some clear of it (off the grid's box), and one far away; each
    loader's partners, out to the largest specimen radius, are those of the test of every
    pair."""
    x, y, r, kind, cluster = _cloud(4, 0.1, 3.0, n=1200)
    kind[-2:], r[-2:] = KIND_FREE, 1e-3  # the cloud's own loaders become specimen spheres
    # rows from well inside the cloud (it ends at |y| = 40 mm) to clear of its box
    top = 1e-3 * np.r_[37.0:45.0:1.0]
    xs = np.linspace(-0.01, 0.01, 21)
    lx, ly = np.meshgrid(xs, np.r_[top, -top])
    lkind = np.where(ly > 0, KIND_TOP, KIND_BOTTOM).ravel().astype(np.int8)
    x = np.r_[x, lx.ravel(), 5.0]
    y = np.r_[y, ly.ravel(), 5.0]
    r = np.r_[r, np.full(lx.size, 5e-4), 0.1]
    kind = np.r_[kind, lkind, KIND_TOP].astype(np.int8)
    cluster = np.r_[cluster, np.full(lx.size + 1, -1)]
    for factor, pad in ((1.0, 2e-5), (1.16, 0.0)):
        got = find_pairs(x, y, r, kind, cluster, factor, pad)
        want = _every_pair(x, y, r, kind, cluster, factor, pad)
        loader_pairs = (kind[want[0]] >= KIND_TOP) | (kind[want[1]] >= KIND_TOP)
        assert 20 < loader_pairs.sum() < lx.size * 10  # some bedded, not all
        np.testing.assert_array_equal(got[0], want[0])
        np.testing.assert_array_equal(got[1], want[1])


def test_a_fragment_far_away_does_not_blow_up_the_grid():
    """One particle a metre off: the cell is widened to about 4 cells per particle."""
    rng = np.random.default_rng(3)
    n = 400
    x, y = rng.uniform(0, 0.01, (2, n))
    x[0], y[0] = 1.0, 1.0
    r = np.full(n, 2e-4)
    kind, cluster = np.full(n, KIND_FREE, dtype=np.int8), np.full(n, -1, dtype=np.int64)
    got = find_pairs(x, y, r, kind, cluster, 1.0, 0.0)
    want = _every_pair(x, y, r, kind, cluster, 1.0, 0.0)
    np.testing.assert_array_equal(got[0], want[0])
    np.testing.assert_array_equal(got[1], want[1])


def test_pairs_of_moved_particles_are_the_test_of_every_pair():
    x, y, r, kind, cluster = _cloud(4)
    moved = np.array([3, 40, 41, x.size - 2, x.size - 1, int(np.argmax(r[:-2]))])
    got = pairs_of(moved, x, y, r, kind, cluster, 2e-5)
    i, j = _every_pair(x, y, r, kind, cluster, 1.0, 2e-5)
    mine = np.isin(i, moved) | np.isin(j, moved)
    assert mine.sum() > 20  # the premise: the moved particles have partners
    np.testing.assert_array_equal(got[0], i[mine])
    np.testing.assert_array_equal(got[1], j[mine])


def _rattling_patch(local):
    """An unbonded jittered hexagonal patch, four of its spheres thrown at 5 m/s, at a fixed
    dt: the list is updated whenever one of them has moved half the skin."""
    scene = hex_lattice(20, 20, r=1e-3, jitter=0.05, seed=5)
    state = SimState(scene, bond_tolerance=0.5, skin=2e-4,
                     local_update_min_particles=0 if local else None)
    state.sc[SC_DT] = 2e-8
    rng = np.random.default_rng(6)
    thrown = rng.choice(scene.n, 4, replace=False)
    state.p["vx"][thrown], state.p["vy"][thrown] = rng.uniform(-5.0, 5.0, (2, 4))
    return scene, state


def test_local_updates_keep_every_pair_off_the_list_beyond_the_skin():
    """The invariant that makes a local update safe: a pair not in the list lies farther
    apart than ri + rj + skin at the reference positions, so it cannot touch yet."""
    scene, state = _rattling_patch(local=True)
    updates = 0
    while state.step < 3000:
        _, updated = state.advance(3000 - state.step)
        if not updated:
            break
        updates += 1
        p = state.p
        i, j = np.triu_indices(scene.n, 1)
        off = ~np.isin(i * scene.n + j, state.inter["i"] * scene.n + state.inter["j"])
        gap = np.hypot(p["xref"][j] - p["xref"][i], p["yref"][j] - p["yref"][i]) \
            - scene.r[i] - scene.r[j]
        assert np.all(gap[off] > state.skin)
    # both kinds happen: the thrown spheres set their neighbours moving, and once more than
    # LOCAL_UPDATE_MAX_MOVED distinct particles have moved the list is searched again
    assert state.n_local_updates > 10 and state.n_rebuilds > 1


def test_local_updates_follow_the_same_trajectory_as_full_rebuilds():
    """At a fixed dt the forces come from the same touching pairs, so the trajectory is the
    full rebuild's to the last bit (a listed pair that does not touch adds nothing)."""
    runs = []
    for local in (False, True):
        _, state = _rattling_patch(local)
        state.run(20000)
        runs.append(state)
    full, local = runs
    assert local.n_local_updates > 10 and full.n_local_updates == 0
    for name in ("x", "y", "vx", "vy", "w"):
        np.testing.assert_array_equal(local.p[name], full.p[name])
