"""Contact detection finds exactly the pairs a test of every pair finds, on polydisperse sets."""

import numpy as np
import pytest

from ctdem.codes import KIND_BOTTOM, KIND_FREE, KIND_MEMBER, KIND_TOP
from ctdem.dem._kernels_contacts import find_pairs


def _every_pair(x, y, r, kind, cluster, factor, pad):
    """The O(n^2) answer: i < j within factor (ri + rj) + pad, not two loaders nor one
    cluster's members, sorted by i n + j."""
    i, j = np.triu_indices(x.size, 1)
    near = np.hypot(x[j] - x[i], y[j] - y[i]) <= factor * (r[i] + r[j]) + pad
    loaders = (kind[i] >= KIND_TOP) & (kind[j] >= KIND_TOP)
    same = (cluster[i] >= 0) & (cluster[i] == cluster[j])
    keep = near & ~loaders & ~same
    return i[keep], j[keep]


@pytest.mark.parametrize("r_min_mm, r_max_mm, seed", [
    (0.05, 6.0, 0),     # the paper's random mesostructure: fines to the largest grain
    (0.175, 1.0, 1),    # a sample disc's matrix
    (0.5, 0.5, 2),      # equal radii: each pair from the higher index
])
def test_find_pairs_is_the_test_of_every_pair(r_min_mm, r_max_mm, seed):
    rng = np.random.default_rng(seed)
    n = 1500
    # log-uniform radii (most spheres small, a few large), a loose 2-D cloud, a few
    # clusters and two loading bodies, one of them huge
    r = 1e-3 * np.exp(rng.uniform(np.log(r_min_mm), np.log(r_max_mm), n))
    x, y = rng.uniform(-0.04, 0.04, (2, n))
    kind = np.full(n, KIND_FREE, dtype=np.int8)
    cluster = np.full(n, -1, dtype=np.int64)
    members = rng.choice(n - 2, 60, replace=False)
    kind[members], cluster[members] = KIND_MEMBER, np.arange(60) % 6
    kind[-2], kind[-1] = KIND_TOP, KIND_BOTTOM
    r[-2], y[-2] = 0.2, 0.24
    x[-1], y[-1] = 0.0, -0.041
    for factor, pad in ((1.0, 2e-5), (1.1, 0.0)):
        got = find_pairs(x, y, r, kind, cluster, factor, pad)
        want = _every_pair(x, y, r, kind, cluster, factor, pad)
        assert got[0].size > n // 5  # the premise: many pairs to find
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
