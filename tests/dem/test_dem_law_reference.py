"""The Numba contact law against the NumPy reference of tests/reference.py (tiny inputs)."""

import numpy as np

from ctdem.dem._kernels_law import compute_forces
from ctdem.dem.contacts import index_blocks
from reference import law_step

R = 1e-3
KN = 2e7
DT = 1e-8


def _pairs():
    """Seven disjoint pairs, one per branch of the law (physics-spec 2.1)."""
    # name: (gap or -overlap of the centres, u0, bonded, state, tangential speed of body 2)
    cases = {
        "elastic bond": (-2e-8, 1e-8, True, 1, 0.0),
        "tensile break": (+2e-6, 0.0, True, 1, 0.0),
        "shear break, Fn > 0": (-3e-8, 0.0, True, 1, 1e4),
        "shear break, Fn < 0": (+1e-8, 0.0, True, 1, 1e4),
        "friction slip": (-4e-8, 0.0, False, 1, 50.0),
        "fresh contact": (-1e-8, 0.0, False, 0, 0.2),
        "candidate apart": (+1e-6, 0.0, False, 0, 0.0),
    }
    n = 2 * len(cases)
    x = np.zeros(n)
    y = np.zeros(n)
    vx = np.zeros(n)
    vy = np.zeros(n)
    w = np.zeros(n)
    r = np.full(n, R)
    k = len(cases)
    ci = np.arange(0, n, 2, dtype=np.int64)
    cj = ci + 1
    state = np.zeros(k, np.int8)
    bond = np.full(k, -1, np.int64)
    u0 = np.zeros(k)
    for c, (gap, u, bonded, st, vt) in enumerate(cases.values()):
        y[ci[c]] = 0.01 * c
        y[cj[c]] = 0.01 * c
        x[ci[c]] = 0.0
        x[cj[c]] = 2 * R + gap
        vy[cj[c]] = vt
        state[c] = st
        u0[c] = u
        bond[c] = c if bonded else -1
    kn = np.full(k, KN)
    ks = 0.2 * kn
    tanphi = np.full(k, np.tan(np.radians(18.0)))
    an = np.where(bond >= 0, 25e6 * R * R, 0.0)
    as_ = np.where(bond >= 0, 140e6 * R * R, 0.0)
    fsx = np.zeros(k)
    fsy = np.zeros(k)
    fsy[4] = 0.1  # a stored shear force carried into this step
    cnx = np.ones(k)
    cny = np.zeros(k)
    b_mode = np.zeros(k, np.uint8)
    return list(cases), dict(ci=ci, cj=cj, state=state, bond=bond, u0=u0, kn=kn, ks=ks,
                             tanphi=tanphi, an=an, as_=as_, fsx=fsx, fsy=fsy, cnx=cnx, cny=cny,
                             x=x, y=y, vx=vx, vy=vy, w=w, r=r, b_mode=b_mode)


def _kernel(a, nchunk=1):
    """The law of one step on ``nchunk`` blocks of particles (forces summed per particle)."""
    a = {k: v.copy() for k, v in a.items()}
    n = a["x"].size
    nc = a["ci"].size
    fn = np.zeros(nc)
    b_step = np.full(a["b_mode"].size, -1, np.int64)
    acc = np.zeros((2 * nchunk, 16))
    fx, fy, tq = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
    blocks = {"i": a["ci"], "j": a["cj"]}
    index_blocks(blocks, n, nchunk)
    names = ("p_first", "x_start", "x_k", "x_slot", "in_start", "in_end")
    slots = ("out_fx", "out_fy", "out_tq", "in_fx", "in_fy", "in_tq")
    compute_forces(nchunk, *(blocks[k] for k in names), a["ci"], a["cj"], a["state"], a["bond"],
                   a["u0"], a["kn"], a["ks"], a["tanphi"], a["an"], a["as_"], fn, a["fsx"],
                   a["fsy"], a["cnx"], a["cny"], a["x"], a["y"], a["vx"], a["vy"], a["w"],
                   a["r"], b_step, a["b_mode"], DT, 7, np.inf, False, acc,
                   *(blocks[k] for k in slots), fx, fy, tq)
    return dict(fn=fn, fsx=a["fsx"], fsy=a["fsy"], fx=fx, fy=fy, tq=tq, b_mode=a["b_mode"],
                b_step=b_step, state=a["state"], crossing=blocks["x_k"].size,
                friction=acc[:, 0].sum(), removed=acc[:, 2:6].sum())


def test_every_branch_matches_the_reference_bit_for_bit():
    names, a = _pairs()
    ref = law_step(**a, dt=DT)
    got = _kernel(a)
    for key in ("fn", "fsx", "fsy", "fx", "fy", "tq"):
        assert np.array_equal(got[key], ref[key]), key
    mode = dict(zip(names, got["b_mode"]))
    assert mode["elastic bond"] == 0 and mode["tensile break"] == 1
    assert mode["shear break, Fn > 0"] == 2 and mode["shear break, Fn < 0"] == 2
    assert np.array_equal(got["b_mode"] == 1, ref["tensile"])
    assert np.array_equal(got["b_mode"] == 2, ref["shear"])
    assert np.array_equal(got["b_step"][got["b_mode"] > 0], [7, 7, 7])
    k = {name: c for c, name in enumerate(names)}
    # numbers the spec fixes
    assert np.isclose(got["fn"][k["elastic bond"]], KN * (2e-8 - 1e-8), rtol=1e-6)
    assert got["fn"][k["tensile break"]] == 0.0 and got["fx"][2 * k["tensile break"]] == 0.0
    assert got["fn"][k["shear break, Fn < 0"]] == 0.0  # normal force zeroed for the step
    c = k["shear break, Fn > 0"]
    assert np.isclose(np.hypot(got["fsx"][c], got["fsy"][c]), got["fn"][c] * a["tanphi"][c],
                      rtol=1e-12)
    c = k["friction slip"]
    assert np.isclose(np.hypot(got["fsx"][c], got["fsy"][c]), got["fn"][c] * a["tanphi"][c],
                      rtol=1e-12)
    c = k["fresh contact"]
    assert got["state"][c] == 1
    assert np.isclose(got["fsy"][c], -a["ks"][c] * 0.2 * 2 * R / (2 * R - 1e-8) * DT, rtol=1e-9)
    assert got["fn"][k["candidate apart"]] == 0.0 and got["state"][k["candidate apart"]] == 0


def test_forces_do_not_depend_on_the_blocks_on_a_random_cluster():
    rng = np.random.default_rng(4)
    n = 30
    x = rng.uniform(0, 8 * R, n)
    y = rng.uniform(0, 8 * R, n)
    r = rng.uniform(0.9 * R, 1.4 * R, n)
    ci, cj = np.triu_indices(n, 1)
    close = np.hypot(x[cj] - x[ci], y[cj] - y[ci]) < (r[ci] + r[cj]) * 1.05
    ci = ci[close].astype(np.int64)
    cj = cj[close].astype(np.int64)
    k = ci.size
    bond = np.where(rng.random(k) < 0.6, np.arange(k), -1).astype(np.int64)
    un0 = r[ci] + r[cj] - np.hypot(x[cj] - x[ci], y[cj] - y[ci])
    a = dict(ci=ci, cj=cj, state=np.where(bond >= 0, 1, rng.integers(0, 2, k)).astype(np.int8),
             bond=bond, u0=np.where(bond >= 0, un0 * rng.uniform(0.9, 1.1, k), 0.0),
             kn=np.full(k, KN), ks=np.full(k, 0.2 * KN), tanphi=np.full(k, 0.32),
             an=np.where(bond >= 0, 0.5 * rng.uniform(0, 1, k), 0.0),
             as_=np.where(bond >= 0, 2.0 * rng.uniform(0, 1, k), 0.0),
             fsx=rng.normal(0, 0.05, k), fsy=rng.normal(0, 0.05, k),
             cnx=np.ones(k), cny=np.zeros(k), x=x, y=y, vx=rng.normal(0, 1, n),
             vy=rng.normal(0, 1, n), w=rng.normal(0, 1e3, n), r=r, b_mode=np.zeros(k, np.uint8))
    cand = a["state"] == 0  # candidates hold no stored force (as after a rebuild)
    a["fsx"][cand] = 0.0
    a["fsy"][cand] = 0.0
    s = _kernel(a, nchunk=1)
    assert s["crossing"] == 0 and s["removed"] > 0.0
    for nchunk in (2, 5):  # most interactions cross between blocks of 15 and 6 particles
        g = _kernel(a, nchunk=nchunk)
        assert g["crossing"] > 0.3 * k
        for key in ("fn", "fsx", "fsy", "fx", "fy", "tq", "b_mode", "b_step", "state"):
            assert np.array_equal(s[key], g[key]), key
        # energies are summed per block: equal to round-off
        for key in ("friction", "removed"):
            assert np.isclose(s[key], g[key], rtol=1e-13, atol=0.0), key
    ref = law_step(**a, dt=DT)
    assert ref["active"].sum() >= 10 and (s["b_mode"] > 0).sum() >= 1
    for key in ("fn", "fsx", "fsy"):
        assert np.array_equal(s[key], ref[key]), key
    for key in ("fx", "fy", "tq"):  # np.add.at sums in another order
        assert np.allclose(s[key], ref[key], rtol=1e-12, atol=1e-12 * np.abs(ref[key]).max())
