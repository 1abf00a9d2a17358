"""Numerical stability at the extremes of the knobs (issue 6): each test asserts behaviour.

Time step (bounded at 0.95 critical, refused above, stopped when it becomes unstable),
damping (0: energy conserved; 0.9: the quasi-static peak), stiffness contrast of the loading
bodies, loading rate (inertial number, rate guard), strengths (T -> 0, T -> huge) and
geometry (smallest disc, one cluster, all aggregate, memory predicted before the run).
"""

import logging
import math

import h5py
import numpy as np
import pytest

from ctdem import memory
from ctdem.analysis.completeness import completeness
from ctdem.config import validate_config
from ctdem.dem import guard
from ctdem.dem.driver import checkpoint_path, prepare, run_scene
from ctdem.dem.driver import prepare as _setup  # the name in a test another change owns
from ctdem.dem.energy import ledger
from ctdem.dem.layout import ISC_STEP, PRM_DAMPING, PRM_VELOCITY, SC_DT, SC_P
from ctdem.dem.loading import top_displacement
from ctdem.dem.scene import build_scene, materials_from_config
from ctdem.dem.synthetic import lattice_disc
from ctdem.dem.timestep import critical_dt
from ctdem.errors import InputError
from ctdem.memory import available_bytes
from dem_helpers import hex_lattice, make_state, total_energy

R = 0.5e-3
QUIET = {"control": "velocity", "output_every_steps": 100, "progress_every_steps": 10**7,
         "checkpoint_every_steps": 10**8}
ELASTIC = {"matrix_T_MPa": 1e4, "matrix_C_MPa": 1e4, "itz_T_MPa": 1e4, "itz_C_MPa": 1e4}


def _cfg(material=None, **dem):
    return validate_config({"material": material or {}, "dem": {**QUIET, **dem}})


def _disc(cfg, D=0.008, **kw):
    return lattice_disc(D, R, materials_from_config(cfg["material"]), jitter=0.02, seed=0, **kw)


def _attrs(path):
    with h5py.File(path) as h5:
        return dict(h5.attrs), {k: h5[f"series/{k}"][()] for k in ("P", "v_top", "broken_bonds")}


# -- time step -------------------------------------------------------------------------------
def test_dt_095_critical_stays_bounded_over_1e5_undamped_steps():
    scene = hex_lattice(3, 3, jitter=0.02, seed=3)
    state = make_state(scene, dt=1.0, damping=0.0, tolerance=1.05)
    crit = critical_dt(scene, state.inter, state.p["x"], state.p["y"], include_kr=True)
    state.sc[SC_DT] = 0.95 * crit
    rng = np.random.default_rng(0)
    state.p["vx"][:] = rng.normal(0, 1e-4, scene.n)
    state.p["vy"][:] = rng.normal(0, 1e-4, scene.n)
    state.run(1)
    e0 = total_energy(state)
    x0 = state.p["x"].copy()
    worst_e, worst_x = 0.0, 0.0
    for _ in range(100):
        state.run(1000)
        worst_e = max(worst_e, total_energy(state) / e0)
        worst_x = max(worst_x, float(np.max(np.abs(state.p["x"] - x0))))
    assert state.step == 100001
    # leapfrog at 0.95 of its limit: the on-step energy oscillates but does not grow
    assert worst_e < 1.5
    assert worst_x < 0.05 * R
    assert np.count_nonzero(state.bonds["break_mode"]) == 0


def test_dt_above_critical_is_refused_before_any_output(tmp_path):
    cfg = _cfg(velocity_m_s=0.05)
    scene = _disc(cfg)
    state = prepare(scene, cfg)
    crit = state.dt / cfg["dem"]["dt_safety"]
    out = tmp_path / "sim.h5"
    with pytest.raises(InputError, match="above the critical step"):
        run_scene(scene, _cfg(velocity_m_s=0.05, dt_s=1.02 * crit), out)
    assert not out.exists() and not checkpoint_path(out).exists()


def _gapped_disc(cfg, gap):
    """The lattice disc with both rods moved ``gap`` away: no loader stiffness at step 0."""
    s = _disc(cfg)
    y = s.y.copy()
    y[s.top] += gap
    y[s.bottom] -= gap
    return build_scene(s.x, y, s.r, s.phase, s.cluster, materials=s.materials, top=s.top,
                       bottom=s.bottom, cmod_left=s.cmod_left, cmod_right=s.cmod_right,
                       diameter_m=s.diameter_m, thickness_m=s.thickness_m, source="gapped")


def test_step_that_becomes_unstable_stops_with_checkpoint_in_bounded_steps(tmp_path):
    material = {"loading_stiffness_factor": 1000.0}
    gap, v = 0.3e-3, 0.5
    cfg = _cfg(material, velocity_m_s=v)
    scene = _gapped_disc(cfg, gap)
    state = prepare(scene, cfg)
    crit0 = state.dt / cfg["dem"]["dt_safety"]
    dt = 0.95 * crit0  # stable for the matrix; the 1000x stiffer rod contact is not
    out = tmp_path / "sim.h5"
    with pytest.raises(InputError, match="became unstable") as err:
        run_scene(scene, _cfg(material, velocity_m_s=v, dt_s=dt), out)
    assert "checkpoint" in str(err.value)
    ckpt = checkpoint_path(out)
    assert ckpt.is_file() and not out.exists()
    with h5py.File(ckpt) as h5:
        names = []
        h5.visit(names.append)
        step = int(h5["isc"][ISC_STEP])
        arrays = [h5[n][()] for n in names if isinstance(h5[n], h5py.Dataset)
                  and h5[n].dtype.kind == "f"]
    assert len(arrays) > 10 and all(np.all(np.isfinite(a)) for a in arrays)  # before a blow-up
    # it stops when the rod comes within the skin of the disc: after at least the steps the
    # rod needs to cross the gap less the skin, at most the steps to cross the whole gap
    skin = cfg["dem"]["skin_factor"] * float(np.mean(scene.r[scene.kind < 2]))
    assert (gap - skin) / (v * dt) < step <= gap / (v * dt)


# -- damping ---------------------------------------------------------------------------------
def test_damping_0_conserves_energy_of_a_loaded_elastic_disc_to_1e_6():
    # touching spheres (u0 = 0: YADE's law is conservative) and 0.3 of the critical step
    # (the on-step energy estimate errs by O(dt^2): 3.6e-6 at 0.8)
    cfg = _cfg(ELASTIC, velocity_m_s=0.02, damping=0.0, dt_safety=0.3)
    scene = lattice_disc(0.008, R, materials_from_config(cfg["material"]), jitter=0.0, seed=0)
    state = prepare(scene, cfg)
    while top_displacement(state) < 4e-6:
        state.run(200)
    state.prm[PRM_VELOCITY] = 0.0  # loaders held: no more external work
    state.run(1)

    def stored(st):
        w = ledger(st)["whole"]
        return w["elastic_normal"] + w["elastic_shear"] + w["kinetic"] + w["friction"]

    e0 = stored(state)
    assert e0 > 0 and float(state.sc[SC_P]) > 1.0
    worst = 0.0
    for _ in range(20):
        state.run(1000)
        worst = max(worst, abs(stored(state) / e0 - 1))
    assert worst < 1e-6
    assert ledger(state)["whole"]["damping"] == 0.0


@pytest.mark.slow
def test_damping_09_gives_the_quasi_static_peak_within_1_percent(tmp_path):
    ref = run_scene(_disc(_cfg()), _cfg(velocity_m_s=0.02, damping=0.08), tmp_path / "a.h5")
    heavy = run_scene(_disc(_cfg()), _cfg(velocity_m_s=0.01, damping=0.9), tmp_path / "b.h5")
    assert completeness(heavy["reason"], [])["complete"]
    assert heavy["steps"] > ref["steps"]  # run longer
    assert heavy["p_max"] == pytest.approx(ref["p_max"], rel=0.01)


# -- stiffness contrast ------------------------------------------------------------------------
def _naive_critical(state):
    """sqrt(2 m / K) of every free particle, K the largest diagonal stiffness (NumPy)."""
    s, it = state.scene, state.inter
    x, y = state.p["x"], state.p["y"]
    kx, ky = np.zeros(s.n), np.zeros(s.n)
    for k in range(it["i"].size):
        i, j = it["i"][k], it["j"][k]
        d = np.hypot(x[j] - x[i], y[j] - y[i])
        nx, ny = (x[j] - x[i]) / d, (y[j] - y[i]) / d
        for p in (i, j):
            kx[p] += it["ks"][k] + (it["kn"][k] - it["ks"][k]) * nx * nx
            ky[p] += it["ks"][k] + (it["kn"][k] - it["ks"][k]) * ny * ny
    kr = np.zeros(s.n)
    for k in range(it["i"].size):
        for p in (it["i"][k], it["j"][k]):
            kr[p] += it["ks"][k] * s.r[p] ** 2
    free = np.flatnonzero(s.kind == 0)
    t = np.minimum(s.m[free] / np.maximum(kx, ky)[free], s.inertia[free] / kr[free])
    return math.sqrt(2 * np.min(t)), free[int(np.argmin(t))]


def _energy_at_end(path):
    """The ledger's W, friction and residual (J) in the last row of a sim.h5."""
    with h5py.File(path) as h5:
        return {k: float(h5[f"series/energy/{k}"][-1]) for k in ("W", "friction", "residual")}


@pytest.mark.parametrize("factor", [10.0, 100.0, 1000.0])
def test_stiff_loading_bodies_set_the_step_and_stay_stable(factor, tmp_path):
    material = {**ELASTIC, "loading_stiffness_factor": factor}
    # a 1000x stiffer rod chatters on the sphere under it while seating: W is tiny then and
    # the ledger residual reaches ~11 % of it, above the default stop limit of 10 %; the
    # limit is raised here and the ledger checked at the end instead
    load = {"velocity_m_s": 0.05, "max_displacement_mm": 0.004, "residual_limit": 0.25}
    cfg = _cfg(material, **load)
    scene = _disc(cfg)
    state = _setup(scene, cfg)
    crit, who = _naive_critical(state)
    assert state.dt == pytest.approx(cfg["dem"]["dt_safety"] * crit, rel=1e-9)
    touching = set(state.inter["i"][np.isin(state.inter["j"], scene.top)]) | \
        set(state.inter["j"][np.isin(state.inter["i"], scene.top)])
    if factor >= 100:
        assert who in touching  # the sphere under the rod: the stiffest pair sets dt
    res = run_scene(scene, cfg, tmp_path / "sim.h5")
    attrs, series = _attrs(tmp_path / "sim.h5")
    assert res["reason"] == "displacement limit"
    assert np.all(np.isfinite(series["P"])) and series["P"].max() > 1.0
    assert attrs["dt"] == pytest.approx(state.dt, rel=0.06)  # may grow 5 % per estimate
    # The ledger.  The disc is elastic (no bond breaks), so its only inexact entries are the
    # steps at which a rod contact opens or closes (the sphere under a 1000x rod bounces off
    # it ~600 times while seating): leapfrog's work over such a step is not the spring's
    # energy change.  A contact at penetration a in its last closed step, b past zero in the
    # next, has given kn a (a + b) / 2 to the bodies, and the ledger books the kn a^2 / 2 it
    # held as lost ("friction": a frictional contact pulled apart); a closing step loses
    # kn a b / 2.  So residual = -friction + sum(+-kn a b / 2), each term below
    # kn (v dt)^2 / 8 (v the sphere's speed against the rod): second order in dt, its sign
    # set by where in the step the contact crosses zero.  The last bits of the arithmetic
    # decide that, so the residual differs from CPU to CPU (a one-ulp change of x0 gives
    # -1.3 % to -3.9 % of W at 1000x; -3.2 % on an AMD EPYC).  Openings and closings nearly
    # cancel: over 28 such runs |residual + friction| <= 0.51 % of W at 1000x, 0.06 % at
    # 100x, and 0.13 % at 10x, where the O(dt) error of the damping work (booked at the
    # step-average velocity across a switch of sgn) dominates.  Dropping the damping (1-6 %
    # of W) or the shear spring (9 %), booking the damping with the wrong sign, or W 2 % low
    # fails this (checked by patching the ledger).
    end = _energy_at_end(tmp_path / "sim.h5")
    assert abs(end["residual"] + end["friction"]) < 0.01 * end["W"]
    # At half the step the chatter's error shrinks at least first order: it is second order
    # per opening and the number of openings converges (661 -> 583 at 1000x); measured
    # friction ratios 0.07-0.23 (1000x), 0.13-0.22 (100x), 0.01 (10x), and |residual| at
    # most 0.36 % of W, however the bounces fall.
    half = _cfg(material, **load, dt_safety=0.5 * cfg["dem"]["dt_safety"])
    assert run_scene(_disc(half), half, tmp_path / "half.h5")["reason"] == "displacement limit"
    fine = _energy_at_end(tmp_path / "half.h5")
    assert fine["friction"] <= 0.5 * end["friction"]
    assert abs(fine["residual"]) < 0.01 * fine["W"]


def test_step_shrinks_as_sqrt_of_loader_stiffness():
    dts = {}
    for factor in (100.0, 1000.0):
        cfg = _cfg({"loading_stiffness_factor": factor})
        dts[factor] = prepare(_disc(cfg), cfg).dt
    # rod contact dominates the sphere under it: dt ~ 1/sqrt(k_rod), within the share of
    # that sphere's own bonds
    assert dts[1000.0] / dts[100.0] == pytest.approx(1 / math.sqrt(10), rel=0.15)


# -- loading rate ------------------------------------------------------------------------------
def test_100x_default_rate_warns_and_the_result_says_not_quasi_static(tmp_path, caplog):
    default = validate_config({})["dem"]["velocity_m_s"]
    with caplog.at_level(logging.WARNING, logger="ctdem.dem.guard"):
        run_scene(_disc(_cfg()), _cfg(velocity_m_s=100 * default), tmp_path / "fast.h5")
    assert any("inertial number" in r.getMessage() for r in caplog.records)
    fast, _ = _attrs(tmp_path / "fast.h5")
    assert not fast["quasi_static"]
    assert fast["inertial_number"] > _cfg()["dem"]["guard"]["max_inertial_number"]
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger="ctdem.dem.guard"):
        run_scene(_disc(_cfg()), _cfg(velocity_m_s=default), tmp_path / "slow.h5")
    assert not any("inertial number" in r.getMessage() for r in caplog.records)
    slow, _ = _attrs(tmp_path / "slow.h5")
    assert slow["quasi_static"]
    assert fast["inertial_number"] == pytest.approx(100 * slow["inertial_number"], rel=1e-9)


def _series(kinetic_share):
    """A rising branch of 20 rows and a kinetic share per row: (series, energy)."""
    t = np.linspace(0.0, 1e-3, 21)
    P = np.concatenate([np.linspace(0.0, 100.0, 20), [10.0]])
    W = np.linspace(0.0, 1e-3, 21)
    return {"t": t, "P": P, "v_top": 0.05 * t}, {"W": W, "kinetic": kinetic_share * W}


def test_quasi_static_is_judged_on_the_rising_branch_not_on_the_breaking_row():
    cfg = _cfg(velocity_m_s=0.05)
    scene = _disc(cfg)
    info = guard.before_run(scene, cfg)
    burst = np.full(21, 1e-4)
    burst[19] = 0.03  # the peak row: bonds breaking release 3 % of W as kinetic energy
    attrs = guard.annotate(*_series(burst), info, scene, cfg)
    assert attrs["kinetic_share_peak"] == pytest.approx(0.03)
    assert attrs["kinetic_share_loading"] == pytest.approx(1e-4)
    assert attrs["quasi_static"]
    # inertia all along the rising branch is not quasi-static
    attrs = guard.annotate(*_series(np.full(21, 0.03)), info, scene, cfg)
    assert not attrs["quasi_static"]


def test_inertial_number_formula_and_mass_scaling():
    assert guard.inertial_number(0.02, 0.025, 1e-3, 2600.0, 25e6) == pytest.approx(
        0.02 / 0.025 * 1e-3 * math.sqrt(2600 / 25e6), rel=1e-12)
    cfg = _cfg(velocity_m_s=0.05)
    scene = _disc(cfg)
    plain = guard.before_run(scene, cfg)["inertial_number"]
    scaled = guard.before_run(scene, _cfg(velocity_m_s=0.05, mass_scaling=100.0))
    # density x 100: the inertia of the test x 10 (the step grows by 10 too)
    assert scaled["inertial_number"] == pytest.approx(10 * plain, rel=1e-12)


def test_001x_rate_finishes_within_budget_thanks_to_the_rate_guard(tmp_path, caplog):
    default = validate_config({})["dem"]["velocity_m_s"]
    budget = 150_000
    with caplog.at_level(logging.WARNING, logger="ctdem.dem.guard"):
        res = run_scene(_disc(_cfg()), _cfg(velocity_m_s=0.01 * default, max_steps=budget,
                                            guard={"rate_guard": True}), tmp_path / "g.h5")
    assert any("rate guard" in r.getMessage() for r in caplog.records)
    attrs, series = _attrs(tmp_path / "g.h5")
    assert completeness(res["reason"], [])["complete"]  # the test ended, not the budget
    assert res["steps"] <= budget
    assert 1 < attrs["rate_guard_factor"] < 100
    assert attrs["quasi_static"]
    assert series["broken_bonds"][-1] > 0


def test_rate_guard_refuses_a_budget_only_an_inertial_rate_fits(tmp_path):
    with pytest.raises(InputError, match="inertial number"):
        run_scene(_disc(_cfg()), _cfg(velocity_m_s=0.0002, max_steps=200,
                                      guard={"rate_guard": True}), tmp_path / "g.h5")


# -- strengths ---------------------------------------------------------------------------------
def test_zero_strength_breaks_everything_at_once_and_ends_cleanly(tmp_path):
    tiny = {"matrix_T_MPa": 1e-3, "matrix_C_MPa": 1e-3, "itz_T_MPa": 1e-3, "itz_C_MPa": 1e-3}
    cfg = _cfg(tiny, velocity_m_s=0.02, max_displacement_mm=0.05)
    res = run_scene(_disc(cfg), cfg, tmp_path / "sim.h5")
    assert res["reason"] == "displacement limit"
    with h5py.File(tmp_path / "sim.h5") as h5:
        brk = h5["bonds/break_step"][()]
        P = h5["series/P"][()]
        assert np.all(np.isfinite(P)) and np.all(np.isfinite(h5["series/energy/W"][()]))
        assert np.all(np.isfinite(h5["snapshots/end/x"][()]))
    assert np.all(brk >= 0)  # every bond broke ...
    assert brk.max() < cfg["dem"]["output_every_steps"]  # ... within the first row


def test_huge_strength_no_break_and_linear_p_v_at_the_elastic_stiffness(tmp_path):
    cfg = _cfg(ELASTIC, velocity_m_s=0.02, max_displacement_mm=0.012)
    scene = _disc(cfg)
    run_scene(scene, cfg, tmp_path / "sim.h5")
    attrs, s = _attrs(tmp_path / "sim.h5")
    assert s["broken_bonds"][-1] == 0
    v, P = s["v_top"], s["P"]
    sel = v > 0.4 * v.max()  # past the seating of the rod contacts
    slope, icpt = np.polyfit(v[sel], P[sel], 1)
    fit = slope * v[sel] + icpt
    r2 = 1 - np.sum((P[sel] - fit) ** 2) / np.sum((P[sel] - P[sel].mean()) ** 2)
    assert r2 > 0.998
    # the elastic stiffness: hold the top at two displacements, relax, P/v of the statics
    state = prepare(scene, _cfg(ELASTIC, velocity_m_s=0.02))
    static = []
    for target in (6e-6, 10e-6):
        while top_displacement(state) < target:
            state.run(100)
        state.prm[PRM_VELOCITY] = 0.0
        state.prm[PRM_DAMPING] = 0.8
        state.run(30000)
        static.append((top_displacement(state), float(state.sc[SC_P])))
        state.prm[PRM_VELOCITY] = 0.02
        state.prm[PRM_DAMPING] = 0.08
    k_static = (static[1][1] - static[0][1]) / (static[1][0] - static[0][0])
    assert slope == pytest.approx(k_static, rel=0.03)


# -- geometry ----------------------------------------------------------------------------------
def test_smallest_accepted_disc_runs_and_a_smaller_one_is_refused(tmp_path):
    cfg = _cfg(velocity_m_s=0.02)
    minimum = cfg["dem"]["guard"]["min_particles_across"]
    d_mean = 2 * R * 1.01
    ok = _disc(cfg, D=(minimum + 0.6) * d_mean)
    res = run_scene(ok, cfg, tmp_path / "ok.h5")
    assert completeness(res["reason"], [])["complete"] and res["p_max"] > 0
    small = _disc(cfg, D=(minimum - 1.0) * d_mean)
    with pytest.raises(InputError, match="specimen too small") as err:
        run_scene(small, cfg, tmp_path / "small.h5")
    assert "particle diameters across D" in str(err.value)
    assert not (tmp_path / "small.h5").exists()


def test_single_cluster_specimen_stays_rigid_and_breaks_around_it(tmp_path):
    cfg = _cfg(velocity_m_s=0.02)
    scene = _disc(cfg, D=0.012, clusters=1, cluster_radius_m=2.5e-3)
    assert scene.n_clusters == 1
    members = np.flatnonzero(scene.cluster == 0)
    assert members.size >= 7
    res = run_scene(scene, cfg, tmp_path / "sim.h5")
    assert completeness(res["reason"], [])["complete"]
    with h5py.File(tmp_path / "sim.h5") as h5:
        x, y = h5["snapshots/end/x"][()], h5["snapshots/end/y"][()]
        kind = h5["bonds/kind"][()]
        brk = h5["bonds/break_step"][()]
    d0 = np.hypot(scene.x[members, None] - scene.x[members], scene.y[members, None] - scene.y[members])
    d1 = np.hypot(x[members, None] - x[members], y[members, None] - y[members])
    assert np.max(np.abs(d1 - d0)) < 1e-9 * scene.diameter_m  # rigid
    assert np.any(kind == 1)  # ITZ bonds around it
    assert np.count_nonzero(brk >= 0) > 0


def test_all_aggregate_specimen_has_only_itz_bonds_and_finishes(tmp_path):
    cfg = _cfg(velocity_m_s=0.02)
    s = _disc(cfg, D=0.012)
    spec = s.kind < 2
    # every specimen sphere aggregate, grouped into clusters by 1.5 mm cells (1-4 spheres)
    cell = (np.floor((s.x + 0.01) / 1.5e-3).astype(int) * 100
            + np.floor((s.y + 0.01) / 1.5e-3).astype(int))
    _, cl = np.unique(cell[spec], return_inverse=True)
    cluster = np.full(s.n, -1)
    cluster[spec] = cl
    phase = s.phase.copy()
    phase[spec] = 2
    scene = build_scene(s.x, s.y, np.where(spec, R, s.r), phase, cluster, materials=s.materials,
                        top=s.top, bottom=s.bottom, cmod_left=s.cmod_left,
                        cmod_right=s.cmod_right, diameter_m=s.diameter_m,
                        thickness_m=s.thickness_m, source="all aggregate")
    assert scene.n_clusters > 5 and np.all(scene.phase[spec] == 2)
    res = run_scene(scene, cfg, tmp_path / "sim.h5")
    assert completeness(res["reason"], [])["complete"] and res["p_max"] > 0
    with h5py.File(tmp_path / "sim.h5") as h5:
        kind = h5["bonds/kind"][()]
        brk = h5["bonds/break_step"][()]
        P = h5["series/P"][()]
    assert kind.size > 0 and np.all(kind == 1)  # cluster-cluster bonds are ITZ
    assert np.all(np.isfinite(P)) and np.count_nonzero(brk >= 0) > 0


def _state_bytes(state):
    total = 0
    for obj in (state.p, state.c, state.inter, state.bonds):
        total += sum(a.nbytes for a in obj.values() if isinstance(a, np.ndarray))
    total += sum(v.nbytes for v in vars(state.scene).values() if isinstance(v, np.ndarray))
    total += sum(v.nbytes for v in vars(state).values() if isinstance(v, np.ndarray))
    return total


@pytest.mark.parametrize("D", [0.012, 0.03])
def test_memory_predicted_before_the_run_bounds_what_it_allocates(D):
    cfg = _cfg()
    scene = _disc(cfg, D=D, clusters=2)
    predicted = guard.predict_memory_bytes(scene.n, n_rows=1, n_clusters=scene.n_clusters)
    state = prepare(scene, cfg)
    state.run(50)
    used = _state_bytes(state)
    arrays = predicted - memory.BASE_BYTES
    assert used <= arrays <= 6 * used


def test_largest_specimen_that_fits_and_refusal_above(tmp_path):
    limit = 400 * 2**20
    n_max = guard.largest_particles(limit)
    assert guard.predict_memory_bytes(n_max) <= limit < guard.predict_memory_bytes(n_max + 1)
    assert 10_000 < n_max < 10**6
    cfg = _cfg(guard={"memory_limit_gb": guard.predict_memory_bytes(40) / 2**30})
    scene = _disc(cfg, D=0.012)  # more than 40 particles
    with pytest.raises(InputError, match="at most 40 fit"):
        run_scene(scene, cfg, tmp_path / "sim.h5")
    # the machine's own limit: the largest disc is known before any run
    assert guard.largest_particles(available_bytes()) > 0


def test_the_bedding_in_below_half_the_peak_load_does_not_count():
    """The loading bodies bed in at low load (the paper's random D74 disc: E_k / W 10-21 %
    below 0.3 P_max, 0.2-2 % above 0.5 P_max): only the rows from guard.LOADED_FROM P_max up
    to the peak are judged, and inertia there still is."""
    cfg = _cfg(velocity_m_s=0.05)
    scene = _disc(cfg)
    info = guard.before_run(scene, cfg)
    bedding = np.where(np.linspace(0.0, 100.0, 21) < 100.0 * guard.LOADED_FROM, 0.2, 2e-3)
    attrs = guard.annotate(*_series(bedding), info, scene, cfg)
    assert attrs["kinetic_share_loading"] == pytest.approx(2e-3) and attrs["quasi_static"]
    late = np.where(np.linspace(0.0, 100.0, 21) < 100.0 * guard.LOADED_FROM, 2e-3, 0.05)
    assert not guard.annotate(*_series(late), info, scene, cfg)["quasi_static"]
