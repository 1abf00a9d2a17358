"""The driver: sim.h5 contract, CLI errors, checkpoint/resume after SIGKILL, same bits."""

import os
import signal
import subprocess
import sys
import time
from types import SimpleNamespace

import h5py
import numba
import numpy as np
import pytest
import yaml

from ctdem.analysis.completeness import STOP_CLIMB_BACK, STOP_CMOD_CAP, completeness
from ctdem.cli import main
from ctdem.config import validate_config
from ctdem.dem import driver
from ctdem.dem.driver import STOP_HOLD_ROWS, checkpoint_path, run_scene, stop_reason
from ctdem.dem.layout import ISC_STEP
from ctdem.dem.scene import load_specimen, materials_from_config
from ctdem.dem.synthetic import lattice_disc, write_specimen
from ctdem.errors import InputError
from h5_helpers import datasets

FAST = {"control": "velocity", "velocity_m_s": 0.05, "output_every_steps": 100,
        "progress_every_steps": 5000, "checkpoint_every_steps": 5000}


def _disc(D=0.012, r=0.5e-3, seed=0, clusters=0):
    cfg = validate_config({})
    return lattice_disc(D, r, materials_from_config(cfg["material"]), jitter=0.02, seed=seed,
                        clusters=clusters)


@pytest.fixture(scope="module")
def specimen(tmp_path_factory):
    path = tmp_path_factory.mktemp("spec") / "specimen_D12.h5"
    write_specimen(path, _disc(clusters=2))
    return path


def _config(tmp_path, **dem):
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump({"dem": {**FAST, **dem}}))
    return path


def test_sim_file_follows_the_contract(specimen, tmp_path):
    out = tmp_path / "sim.h5"
    cfg = _config(tmp_path, max_steps=60000)
    assert main(["simulate", str(specimen), "-o", str(out), "--config", str(cfg)]) == 0
    with h5py.File(out) as h5:
        for name in ("step", "t", "v_top", "P", "cmod", "broken_bonds", "coordination"):
            assert h5[f"series/{name}"].shape[0] > 10
        assert h5["series/P"].attrs["units"] == "N"
        P = h5["series/P"][()]
        assert P.max() > 1.0
        for group in ("energy", "energy_band", "energy_rest"):
            for term in ("W", "elastic_normal", "elastic_shear", "friction", "kinetic",
                         "damping", "removed_tensile", "removed_shear", "residual"):
                assert h5[f"series/{group}/{term}"].attrs["units"] == "J"
        e = h5["series/energy"]
        peak = int(np.argmax(P))
        assert abs(e["residual"][peak]) < 0.01 * e["W"][peak]
        assert abs(e["residual"][-1]) < 0.02 * e["W"][-1]
        for name in ("matrix_tension", "matrix_shear", "itz_tension", "itz_shear"):
            assert h5[f"series/broken/{name}"].dtype == np.int64
        nb = h5["bonds/i"].shape[0]
        assert nb > 100 and h5["bonds/break_step"].shape == (nb,)
        assert np.any(h5["bonds/kind"][()] == 1)  # ITZ bonds around the clusters
        for state in ("peak", "end"):
            snap = h5[f"snapshots/{state}"]
            assert snap["bond_state"].shape == (nb,)
            assert snap.attrs["P"] >= 0
        assert h5["snapshots/peak"].attrs["P"] == pytest.approx(P.max())
        assert h5.attrs["particle_steps"] == h5["series/step"][-1] * (h5["particles/r"].shape[0] - 2)
        assert h5.attrs["control"] == "velocity"
        assert h5["series/energy_band"].attrs["band_width_m"] == pytest.approx(4e-3)


def test_missing_specimen_exits_2_without_output(tmp_path, capsys):
    out = tmp_path / "sim.h5"
    assert main(["simulate", str(tmp_path / "none.h5"), "-o", str(out)]) == 2
    assert "file not found" in capsys.readouterr().err
    assert not out.exists()


def test_dt_above_critical_exits_2_without_output(specimen, tmp_path, capsys):
    out = tmp_path / "sim.h5"
    cfg = _config(tmp_path, dt_s=1e-5)
    assert main(["simulate", str(specimen), "-o", str(out), "--config", str(cfg)]) == 2
    assert "above the critical step" in capsys.readouterr().err
    assert not out.exists()


def _series(path):
    with h5py.File(path) as h5:
        out = {}
        h5.visititems(lambda name, obj: out.__setitem__(name, obj[()])
                      if isinstance(obj, h5py.Dataset) and name.startswith(("series", "snap",
                                                                               "bonds")) else None)
    return out


def test_same_bits_for_one_and_two_threads(tmp_path):
    cfg = validate_config({"dem": {**FAST, "max_steps": 1500, "parallel_min_particles": 0}})
    outs = []
    before = numba.get_num_threads()
    try:
        for threads in (1, 2, 2):
            numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
            out = tmp_path / f"sim{len(outs)}.h5"
            run_scene(_disc(seed=3), cfg, out)
            outs.append(_series(out))
    finally:
        numba.set_num_threads(before)
    for other in outs[1:]:
        for name, arr in outs[0].items():
            assert np.array_equal(arr, other[name]), name


@pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs two Numba threads")
def test_a_resume_on_two_threads_runs_the_parallel_kernel_after_one_thread_wrote_it(tmp_path):
    cfg = validate_config({"dem": {**FAST, "max_steps": 1500, "parallel_min_particles": 0,
                                   "checkpoint_every_steps": 500}})
    ref, out = tmp_path / "ref.h5", tmp_path / "sim.h5"
    states = []
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        run_scene(_disc(seed=3), cfg, ref)
        run_scene(_disc(seed=3), cfg, out, stop_at_step=500)
        numba.set_num_threads(2)
        run_scene(_disc(seed=3), cfg, out, resume=True,
                  prepared=lambda state, config: states.append(state))
    finally:
        numba.set_num_threads(before)
    # the one-thread run's checkpoint held "serial only"; the resume's own threads decide
    assert states[0].kernel_choice.steps[True] > 0
    a, b = _series(ref), _series(out)
    assert all(np.array_equal(a[name], b[name]) for name in a)


@pytest.mark.slow
def test_resume_after_sigkill_is_bit_identical(specimen, tmp_path):
    cfg = _config(tmp_path, max_steps=300000, checkpoint_every_steps=20000, stop_fraction=0.0,
                  stop_cmod_over_d=None)
    ref = tmp_path / "ref" / "sim.h5"
    cmd = [sys.executable, "-m", "ctdem.cli", "simulate", str(specimen), "--config", str(cfg),
           "--threads", "1"]
    subprocess.run(cmd + ["-o", str(ref)], check=True, capture_output=True)
    out = tmp_path / "run" / "sim.h5"
    proc = subprocess.Popen(cmd + ["-o", str(out)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    ckpt = checkpoint_path(out)
    deadline = time.monotonic() + 120
    while not ckpt.exists() and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(0.2)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert ckpt.exists() and not out.exists()
    with h5py.File(ckpt) as h5:
        killed_at = int(h5["isc"][ISC_STEP])
    assert 0 < killed_at < 300000
    subprocess.run(cmd + ["-o", str(out), "--resume"], check=True, capture_output=True)
    a, b = _series(ref), _series(out)
    assert a.keys() == b.keys()
    for name in a:
        assert np.array_equal(a[name], b[name]), name


def test_growing_residual_stops_with_a_checkpoint(tmp_path):
    cfg = validate_config({"dem": {**FAST, "max_steps": 20000, "residual_limit": 1e-12}})
    out = tmp_path / "sim.h5"
    with pytest.raises(InputError, match="energy residual"):
        run_scene(_disc(seed=4), cfg, out)
    assert checkpoint_path(out).exists() and not out.exists()


@pytest.mark.slow
def test_cmod_servo_follows_the_target_and_may_back_off(tmp_path):
    cfg = validate_config({"dem": {"control": "cmod", "cmod_rate_m_s": 0.002,
                                   "servo_max_velocity_m_s": 0.02, "output_every_steps": 100,
                                   "progress_every_steps": 10 ** 6}})
    out = tmp_path / "sim.h5"
    res = run_scene(_disc(D=0.016, seed=5), cfg, out)
    with h5py.File(out) as h5:
        t = h5["series/t"][()]
        cmod = h5["series/cmod"][()]
        v = h5["series/v_top"][()]
        P = h5["series/P"][()]
    assert completeness(res["reason"], [])["complete"]
    k = int(np.argmax(P))
    # before the peak CMOD tracks rate x t (lag = rate / gain per unit dCMOD/dv, small)
    sel = (t > 0.3 * t[k]) & (t < t[k])
    assert np.max(np.abs(cmod[sel] - 0.002 * t[sel])) < 0.25 * 0.002 * t[k]
    # after it the crack runs ahead of the target: the servo stops pushing or backs off
    assert np.min(np.diff(v[k:])) <= 0.0


def _stop_rows(v_top_mm, cmod_mm, P=0.0, rows=STOP_HOLD_ROWS, stop_cmod_over_d=None,
               post80=True):
    """Feed ``rows`` output rows to the stop rule after a peak of 100 N at v 0.2 mm (D 40 mm);
    ``post80``: P fell below 0.8 P_max after the peak at some earlier row."""
    state = SimpleNamespace(step=1000, scene=SimpleNamespace(cmod_left=np.array([0]),
                                                             diameter_m=0.04))
    rec = SimpleNamespace(p_max=100.0, peak_cmod=5e-6, peak_v=0.2e-3, below=0,
                          snaps={"post80": {}} if post80 else {})
    dem = {"max_steps": 10 ** 9, "max_displacement_mm": None, "max_cmod_mm": None,
           "stop_fraction": 0.8, "stop_cmod_over_d": stop_cmod_over_d}
    row = {"v_top": 1e-3 * v_top_mm, "cmod": 1e-3 * cmod_mm, "P": P, "broken_bonds": 900}
    return [stop_reason(state, rec, row, dem) for _ in range(rows)]


def test_stop_rule_needs_the_crack_open_or_the_top_moved_on():
    # a loader that lost contact just after the peak (P = 0, CMOD back below its peak
    # value, the top not yet moved on by its peak displacement) does not end the test
    assert _stop_rows(0.3, 0.004) == [None] * STOP_HOLD_ROWS
    # the crack opened at the gauge (CMOD >= 2 x peak): stop after the hold rows
    assert _stop_rows(0.25, 0.011)[-1].startswith("P below 0.80 P_max")
    assert _stop_rows(0.25, 0.011)[:-1] == [None] * (STOP_HOLD_ROWS - 1)
    # a disc that split away from the gauge (CMOD 2 x peak never reached) stops once the
    # top has moved on by its peak displacement with P still below the fraction
    assert _stop_rows(0.4, 0.008)[-1].startswith("P below 0.80 P_max")
    assert _stop_rows(0.4, 0.008, P=90.0) == [None] * STOP_HOLD_ROWS


def test_stop_rule_ends_a_test_whose_crack_is_open_through():
    # CMOD grown by 0.06 mm = 1.5 per mille of D = 40 mm since the peak (5 um), past the
    # peak: stop at once, whatever P (the halves of a split disc bearing on wide strips again)
    assert _stop_rows(0.25, 0.065, P=90.0, stop_cmod_over_d=0.0015)[0] == (
        "CMOD past 1.5 per mille of D after the peak")
    assert _stop_rows(0.25, 0.064, P=90.0, stop_cmod_over_d=0.0015) == [None] * STOP_HOLD_ROWS
    # not before the peak (P at P_max), nor with the criterion off
    assert _stop_rows(0.25, 0.06, P=100.0, stop_cmod_over_d=0.0015) == [None] * STOP_HOLD_ROWS
    assert _stop_rows(0.25, 0.06, P=90.0) == [None] * STOP_HOLD_ROWS
    assert completeness("CMOD past 1.5 per mille of D after the peak", [0.0, 1.0])["complete"]


def test_the_crack_open_stop_waits_for_the_state_the_fpz_is_read_at():
    # P never fell below 0.8 P_max after the peak (no post80 snapshot): the test goes on to
    # STOP_CMOD_CAP times the CMOD growth, 4.5 per mille of D = 0.18 mm here
    grown = 0.06 * STOP_CMOD_CAP
    assert _stop_rows(0.25, 0.065, P=90.0, stop_cmod_over_d=0.0015, post80=False) == (
        [None] * STOP_HOLD_ROWS)
    assert _stop_rows(0.25, 0.005 + grown - 0.001, P=90.0, stop_cmod_over_d=0.0015,
                      post80=False) == [None] * STOP_HOLD_ROWS
    reason = _stop_rows(0.25, 0.005 + grown + 0.001, P=90.0, stop_cmod_over_d=0.0015,
                        post80=False)[0]
    assert reason == "CMOD past 4.5 per mille of D after the peak"
    assert completeness(reason, [0.0, 1.0])["complete"]
    # while it waits, P climbing back to STOP_CLIMB_BACK P_max (the halves bear on the loaders
    # again) ends it, before that load can pass the split's peak and stand as P_max
    climbed = 100.0 * STOP_CLIMB_BACK
    assert _stop_rows(0.25, 0.065, P=climbed - 0.1, stop_cmod_over_d=0.0015, post80=False) == (
        [None] * STOP_HOLD_ROWS)
    reason = _stop_rows(0.25, 0.065, P=climbed, stop_cmod_over_d=0.0015, post80=False)[0]
    assert reason == "CMOD past 1.5 per mille of D after the peak, P back at 0.95 P_max"
    assert completeness(reason, [0.0, 1.0])["complete"]
    # not before the crack is open through
    assert _stop_rows(0.25, 0.064, P=climbed, stop_cmod_over_d=0.0015, post80=False) == (
        [None] * STOP_HOLD_ROWS)


def test_resume_of_a_finished_run_changes_nothing(specimen, tmp_path, caplog):
    cfg = validate_config({"dem": {**FAST, "max_steps": 4000}})
    out = tmp_path / "sim.h5"
    first = run_scene(_scene(specimen, cfg), cfg, out)
    before, stamp = datasets(out), out.stat().st_mtime_ns
    with caplog.at_level("INFO"):
        again = run_scene(_scene(specimen, cfg), cfg, out, resume=True)
    assert again["unchanged"] and again["steps"] == first["steps"] == 4000
    assert out.stat().st_mtime_ns == stamp
    assert any("nothing to do" in r.getMessage() for r in caplog.records)
    out.unlink()  # a finished checkpoint without its sim.h5: written again, no step taken
    third = run_scene(_scene(specimen, cfg), cfg, out, resume=True)
    assert third["steps"] == 4000
    after = datasets(out)
    assert before.keys() == after.keys()
    assert all(np.array_equal(before[k], after[k]) for k in before)


def test_a_run_an_older_stop_rule_ended_goes_on_from_its_checkpoint(specimen, tmp_path,
                                                                    monkeypatch, caplog):
    cfg = validate_config({"dem": {**FAST, "max_steps": 4000}})
    ref = run_scene(_scene(specimen, cfg), cfg, tmp_path / "ref.h5")
    out = tmp_path / "sim.h5"
    real = driver.stop_reason

    def older_rule(state, rec, row, dem):  # a rule that ended the test at step 1500
        return "an older rule" if state.step >= 1500 else real(state, rec, row, dem)

    monkeypatch.setattr(driver, "stop_reason", older_rule)
    assert run_scene(_scene(specimen, cfg), cfg, out)["steps"] == 1500
    monkeypatch.setattr(driver, "stop_reason", real)
    with caplog.at_level("INFO"):
        again = run_scene(_scene(specimen, cfg), cfg, out, resume=True)
    assert any("where this code's stop rule goes on" in r.getMessage() for r in caplog.records)
    assert again["steps"] == ref["steps"] == 4000 and again["reason"] == ref["reason"]
    a, b = _series(tmp_path / "ref.h5"), _series(out)
    assert all(np.array_equal(a[name], b[name]) for name in a)


def test_a_checkpoint_of_other_settings_is_set_aside_and_the_run_starts_afresh(specimen,
                                                                               tmp_path):
    old = validate_config({"dem": {**FAST, "max_steps": 3000}})
    new = validate_config({"dem": {**FAST, "max_steps": 3000, "damping": 0.1}})
    out = tmp_path / "sim.h5"
    run_scene(_scene(specimen, old), old, out)
    with pytest.raises(InputError, match="checkpoint made with other parameters"):
        run_scene(_scene(specimen, new), new, out, resume=True)
    clean = tmp_path / "clean" / "sim.h5"
    run_scene(_scene(specimen, new), new, clean)
    run_scene(_scene(specimen, new), new, out, resume=True, foreign_checkpoint="set_aside")
    aside = list(tmp_path.glob("sim.ckpt.set-aside-*.h5"))
    assert len(aside) == 1
    a, b = datasets(clean), datasets(out)
    assert all(np.array_equal(a[k], b[k]) for k in a if not k.startswith("provenance"))


def test_wall_time_checkpoints_leave_the_bits_alone(specimen, tmp_path):
    every_step = validate_config({"dem": {**FAST, "max_steps": 3000}})
    often = validate_config({"dem": {**FAST, "max_steps": 3000, "checkpoint_every_s": 1e-9}})
    run_scene(_scene(specimen, every_step), every_step, tmp_path / "a.h5")
    run_scene(_scene(specimen, often), often, tmp_path / "b.h5")
    a, b = datasets(tmp_path / "a.h5"), datasets(tmp_path / "b.h5")
    assert all(np.array_equal(a[k], b[k]) for k in a)


def _scene(specimen, cfg):
    return load_specimen(specimen, cfg["material"])
