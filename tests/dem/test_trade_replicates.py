"""The trade study's round-off replicates (benchmarks/trade/tradelib.py), on run folders
written here: what each replicate runs, and how a specimen's row averages them."""

import json
import math
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks" / "trade"))

import tradelib  # noqa: E402


@pytest.fixture(scope="module")
def study():
    with open(ROOT / "benchmarks" / "trade" / "config.yaml") as fh:
        return yaml.safe_load(fh)


def _write_run(folder, sigma, particle_steps=1000, wall_s=2.0, quasi_static=True):
    folder.mkdir(parents=True)
    metrics = {"particles": 100, "sigma_max_MPa": sigma, "v_over_D_peak": 1e-3,
               "alpha_deg": 80.0, "fpz_width_mm": 4.0, "broken_bonds_peak": 10,
               "energy_residual_peak": 1e-3}
    (folder / "metrics.json").write_text(json.dumps(metrics))
    with h5py.File(folder / "sim.h5", "w") as h5:
        h5.attrs.update({"dt": 1e-8, "particle_steps": particle_steps, "wall_s": wall_s,
                         "quasi_static": quasi_static, "inertial_number": 1e-6})


def test_replicates_perturb_dt_only_and_only_on_the_listed_settings(study):
    rep = study["round_off_replicates"]
    setting = rep["settings"][0]
    assert tradelib.replicate_count(study, "ct45s0", setting) == rep["count"]["ct"]
    assert tradelib.replicate_count(study, "rnd74s0", setting) == rep["count"]["random"]
    unlisted = next(s for s in study["settings"] if s not in rep["settings"])
    assert tradelib.replicate_count(study, "ct45s0", unlisted) == 1
    base = tradelib.setting_dem(study, setting)
    assert tradelib.replicate_dem(study, setting, 0) == base
    third = tradelib.replicate_dem(study, setting, 3)
    assert {k for k in base if base[k] != third[k]} == {"dt_safety"}
    assert third["dt_safety"] / base["dt_safety"] - 1 == pytest.approx(
        3 * rep["relative_dt_step"], rel=1e-6)
    # no replicate repeats the noise-floor setting (same dt change, other sign)
    floor = tradelib.setting_dem(study, "reference_perturbed")["dt_safety"]
    assert all(tradelib.replicate_dem(study, study["reference"], k)["dt_safety"] != floor
               for k in range(rep["count"]["ct"]))
    runs = tradelib.replicate_runs(study, "out", "ct45s0", setting)
    assert runs == ["out/runs/ct45s0/" + setting] + [
        f"out/runs/ct45s0/{setting}/r{k}" for k in range(1, rep["count"]["ct"])]


def test_a_specimens_row_is_the_mean_over_its_replicates(tmp_path):
    study = {"base_dem": {"velocity_m_s": 0.05, "dt_safety": 0.8, "damping": 0.08},
             "reference": "ref",
             "round_off_replicates": {"relative_dt_step": -1e-9, "count": {"ct": 3, "random": 1},
                                      "settings": ["ref"]},
             "settings": {"ref": {"knob": "reference", "value": 0, "dem": {}}},
             "ct": {"variants": {"default": {"grading": [{"d_min_mm": 0.35}]}}}}
    sigmas = [1.0, 1.2, 1.4]
    for k, (sigma, wall) in enumerate(zip(sigmas, (1.0, 2.0, 6.0))):
        folder = tmp_path / "runs" / "ct45s0" / "ref" / (f"r{k}" if k else "")
        _write_run(folder, sigma, particle_steps=1000 + k, wall_s=wall,
                   quasi_static=k != 2)
    row = tradelib._row(study, "ct45s0", "ref", tmp_path)
    assert row["round_off_replicates"] == 3
    assert row["sigma_max"] == pytest.approx(1.2)
    assert row["sigma_max_replicate_sd"] == pytest.approx(0.2 / 1.2)
    assert row["wall_s"] == pytest.approx(3.0)
    assert row["particle_steps"] == 1001
    assert row["quasi_static"] is False  # one replicate was not
    # a setting without replicates is its one run, with no scatter
    study["round_off_replicates"]["settings"] = []
    one = tradelib._row(study, "ct45s0", "ref", tmp_path)
    assert (one["round_off_replicates"], one["sigma_max"], one["sigma_max_replicate_sd"]) \
        == (1, 1.0, 0.0)
    assert one["quasi_static"] is True
    assert math.isfinite(one["particle_steps_per_s"])
    assert np.isclose(one["particle_steps_per_s"], 1000 / 1.0)


def test_only_replicated_settings_are_preset_candidates_and_carry_their_own_keys(tmp_path):
    study = {"base_dem": {"velocity_m_s": 0.05, "dt_safety": 0.8, "damping": 0.08},
             "reference": "ref",
             "round_off_replicates": {"relative_dt_step": -1e-9, "count": {"ct": 2, "random": 1},
                                      "settings": ["ref"]},
             "settings": {"ref": {"knob": "reference", "value": 0, "dem": {}},
                          "skin": {"knob": "neighbour_list", "value": 0.4,
                                   "dem": {"skin_factor": 0.4}}},
             "ct": {"variants": {"default": {"grading": [{"d_min_mm": 0.35}]}}}}
    for folder in ("ref", "ref/r1", "skin"):
        _write_run(tmp_path / "runs" / "ct45s0" / folder, 1.0)
    assert tradelib._row(study, "ct45s0", "ref", tmp_path)["selectable"] is True
    single = tradelib._row(study, "ct45s0", "skin", tmp_path)
    # one draw of a chaotic peak is shown in the table but never chosen as a preset
    assert single["selectable"] is False
    # the preset's dem keys are every key the setting changes, not only the named knobs
    assert json.loads(single["dem"])["skin_factor"] == 0.4
    # without a replicate design every pure dem setting is a candidate
    del study["round_off_replicates"]
    assert tradelib._row(study, "ct45s0", "skin", tmp_path)["selectable"] is True


def test_the_candidates_run_once_on_the_extra_seeds_and_every_setting_on_the_own(study):
    runs = tradelib.study_runs(study)
    assert len(runs) == len(set(runs))
    candidates = study["round_off_replicates"]["settings"]
    for kind, prefix in (("ct", "ct"), ("random", "rnd")):
        own, extra = study[kind]["seeds"], tradelib.extra_seeds(study, kind)
        assert len(extra) == study["candidate_extra_seeds"][kind]
        assert not set(own) & set(extra)
        name = f"{prefix}{study[kind]['diameter_mm']:g}s"
        for seed in own:
            assert {s for spec, s in runs if spec == f"{name}{seed}"} == set(study["settings"])
        for seed in extra:
            spec = f"{name}{seed}"
            assert {s for sp, s in runs if sp == spec} == set(candidates)
            assert all(tradelib.replicate_count(study, spec, s) == 1 for s in candidates)
        assert tradelib.replicate_count(study, f"{name}{own[0]}", candidates[0]) \
            == study["round_off_replicates"]["count"][kind]
    # without extra seeds the study is every setting on every own seed
    plain = {**study, "candidate_extra_seeds": {}}
    assert len(tradelib.study_runs(plain)) == len(study["settings"]) * (
        len(study["ct"]["seeds"]) + len(study["random"]["seeds"]))


def test_the_round_off_sd_pools_only_the_specimens_with_replicates(tmp_path):
    study = {"base_dem": {"velocity_m_s": 0.05, "dt_safety": 0.8, "damping": 0.08},
             "reference": "ref",
             "round_off_replicates": {"relative_dt_step": -1e-9, "count": {"ct": 2, "random": 1},
                                      "settings": ["ref"]},
             "candidate_extra_seeds": {"ct": 2},
             "settings": {"ref": {"knob": "reference", "value": 0, "dem": {}}},
             "ct": {"diameter_mm": 45, "seeds": [0],
                    "variants": {"default": {"grading": [{"d_min_mm": 0.35}]}}},
             "random": {"diameter_mm": 74, "seeds": [0],
                        "variants": {"default": {"grading": [{"d_min_mm": 0.4}]}}}}
    _write_run(tmp_path / "runs" / "ct45s0" / "ref", 1.0)
    _write_run(tmp_path / "runs" / "ct45s0" / "ref" / "r1", 1.2)
    for spec, sigma in (("ct45s1", 1.5), ("ct45s2", 0.9), ("rnd74s0", 1.0)):
        _write_run(tmp_path / "runs" / spec / "ref", sigma)
    rows = tradelib.build_table(study, tmp_path)
    assert [r["specimen"] for r in rows] == ["ct45s0", "ct45s1", "ct45s2", "rnd74s0"]
    summary = tradelib.summarise(rows, study).iloc[0]
    assert (summary.seeds_ct, summary.runs_ct, summary.round_off_replicates_ct) == (3, 4, 2)
    # the sd of the one specimen with two runs, not diluted by the single-run seeds
    assert summary.round_off_sd_sigma_max_ct == pytest.approx(np.std([1.0, 1.2], ddof=1) / 1.1)
    assert math.isnan(summary.round_off_sd_sigma_max_random)


def test_a_seeds_error_sd_is_measured_with_and_without_the_replicates(tmp_path):
    study = {"base_dem": {"velocity_m_s": 0.05, "dt_safety": 0.8, "damping": 0.08},
             "reference": "ref",
             "round_off_replicates": {"relative_dt_step": -1e-9, "count": {"ct": 2, "random": 2},
                                      "settings": ["ref", "quick"]},
             "candidate_extra_seeds": {"ct": 2, "random": 2},
             "settings": {"ref": {"knob": "reference", "value": 0, "dem": {}},
                          "quick": {"knob": "loading_rate", "value": 0.1,
                                    "dem": {"velocity_m_s": 0.1}}},
             "ct": {"diameter_mm": 45, "seeds": [0, 1],
                    "variants": {"default": {"grading": [{"d_min_mm": 0.35}]}}},
             "random": {"diameter_mm": 74, "seeds": [0, 1],
                        "variants": {"default": {"grading": [{"d_min_mm": 0.4}]}}}}
    # own seeds: quick's replicate means are +2 % and -2 % off the reference's; extra
    # seeds, one run each: +10 % and -10 %
    quick = {0: (1.01, 1.03), 1: (0.97, 0.99), 2: (1.1,), 3: (0.9,)}
    for prefix in ("ct45s", "rnd74s"):
        for seed, sigmas in quick.items():
            for setting, values in (("ref", (1.0,) * len(sigmas)), ("quick", sigmas)):
                for k, sigma in enumerate(values):
                    _write_run(tmp_path / "runs" / f"{prefix}{seed}" / setting
                               / (f"r{k}" if k else ""), sigma)
    summary = tradelib.summarise(tradelib.build_table(study, tmp_path), study)
    row = summary[summary.setting == "quick"].iloc[0]
    for kind in ("ct", "random"):
        assert row[f"seed_sd_err_sigma_max_replicated_{kind}"] == pytest.approx(
            np.std([0.02, -0.02], ddof=1))
        assert row[f"seed_sd_err_sigma_max_single_{kind}"] == pytest.approx(
            np.std([0.1, -0.1], ddof=1))
        assert (row[f"seeds_{kind}"], row[f"runs_{kind}"]) == (4, 6)
    table = tradelib._replicate_worth(summary, study)
    assert "| quick | 2.8 / 14.1 % (25.0) | 2.8 / 14.1 % (25.0) |" in table
