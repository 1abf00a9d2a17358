"""Presets chosen from the trade table, ``ctdem simulate --preset``, the convergence guard."""

import csv
import json
import math
from pathlib import Path

import h5py
import pytest
import yaml

from ctdem.cli import main
from ctdem.config import validate_config
from ctdem.dem import presets
from ctdem.dem.scene import materials_from_config
from ctdem.dem.synthetic import lattice_disc, write_specimen
from ctdem.errors import InputError

ROOT = Path(__file__).resolve().parents[2]
QUIET = {"control": "velocity", "output_every_steps": 100, "progress_every_steps": 10**7,
         "checkpoint_every_steps": 10**8}


def _rows():
    # setting: (speed-up over the reference, error in sigma_max) on two specimens
    table = {"reference": [(1.0, 0.0), (1.0, 0.0)], "slow": [(1.5, 0.004), (1.6, -0.006)],
             "mid": [(6.0, 0.02), (5.0, -0.025)], "quick": [(20.0, 0.08), (18.0, 0.05)],
             "wild": [(60.0, 0.3), (50.0, 0.2)], "repacked": [(30.0, 0.001), (30.0, 0.001)]}
    rows = []
    for setting, runs in table.items():
        for k, (speedup, err) in enumerate(runs):
            rows.append({"setting": setting, "specimen": f"s{k}", "dem": {"tag": setting},
                         "selectable": setting != "repacked", "speedup": speedup,
                         "err_sigma_max": err, "wall_s": 10.0 / speedup})
    return rows


def test_presets_are_the_cheapest_settings_within_their_tolerance():
    chosen = presets.select_presets(_rows())
    assert chosen["accurate"]["setting"] == "slow"  # 0.6 % <= 1 %, 1.55x
    assert chosen["balanced"]["setting"] == "mid"  # 2.5 % <= 3 %, 5.5x >= 3 x 1.55x
    assert chosen["fast"]["setting"] == "quick"  # 8 % <= 10 %; wild (30 %) is out
    assert chosen["fast"]["max_err_sigma_max"] == pytest.approx(0.08)
    # mean 6.5 %, sd 2.12 %, se 1.5 %: bound 8 %
    assert chosen["fast"]["mean_err_sigma_max"] == pytest.approx(0.065)
    assert chosen["fast"]["err_bound_sigma_max"] == pytest.approx(0.08)
    assert chosen["fast"]["speedup"] == pytest.approx(19.0)
    assert chosen["fast_meets_tenth"]  # 19 >= 10 x 1.55
    assert all(chosen[n]["refuses"] == [] for n in presets.TOLERANCES)
    # a repacked specimen (d_min) is not a dem preset, however cheap
    assert all(chosen[n]["setting"] != "repacked" for n in presets.TOLERANCES)


def test_accurate_and_balanced_must_be_quasi_static():
    rows = _rows()
    for r in rows:
        if r["setting"] == "mid":
            r["quasi_static"] = False  # within 3 %, but the guard flagged its inertia
    chosen = presets.select_presets(rows)
    # slow is quasi-static and within 3 %, but not 3x cheaper than accurate (itself): no
    # setting keeps balanced's promise, and the preset refuses every disc
    assert chosen["balanced"] is None
    assert chosen["fast"]["setting"] == "quick"


def test_a_mean_within_tolerance_but_scattered_runs_do_not_make_a_preset():
    rows = _rows()
    for r in rows:
        if r["setting"] == "slow":
            # mean 0.5 %, but the runs scatter by +-3 %: se 3 %, bound 3.5 % > 1 %
            r["err_sigma_max"] = 0.035 if r["specimen"] == "s0" else -0.025
    chosen = presets.select_presets(rows)
    assert chosen["accurate"]["setting"] == "reference"
    assert chosen["accurate"]["err_bound_sigma_max"] == 0.0
    assert chosen["balanced"]["setting"] == "mid"  # slow's bound 3.5 % > 3 %
    assert chosen["fast_meets_tenth"]  # quick 19x >= 10 x reference's 1x


def test_errors_are_judged_per_specimen_kind():
    rows = _rows()
    for r in rows:
        r["kind"] = "ct" if r["specimen"] == "s0" else "random"
    chosen = presets.select_presets(rows)
    # one run per kind: no standard error, the bound is each kind's own |error|
    assert chosen["accurate"]["setting"] == "slow"
    assert chosen["accurate"]["err_bound_sigma_max"] == pytest.approx(0.006)


def test_a_preset_kept_on_one_kind_only_refuses_the_other():
    rows = _rows()
    for r in rows:
        r["kind"] = "ct" if r["specimen"] == "s0" else "random"
        if r["setting"] == "quick" and r["kind"] == "random":
            r["err_sigma_max"] = 0.3  # quick is 30 % off on the random discs
    chosen = presets.select_presets(rows)
    fast = chosen["fast"]
    assert fast["setting"] == "quick" and fast["refuses"] == ["random"]
    assert fast["kinds"]["ct"]["met"] and not fast["kinds"]["random"]["met"]
    assert fast["kinds"]["random"]["err_bound"] == pytest.approx(0.3)
    assert not chosen["fast_meets_tenth"]


def test_rows_of_a_kind_not_judged_do_not_count():
    rows = [dict(r, kind="ct") for r in _rows()]
    wild = [dict(r, kind="other", err_sigma_max=0.5) for r in _rows() if r["setting"] == "quick"]
    chosen = presets.select_presets(rows + wild, kinds=["ct"])
    assert chosen["fast"]["setting"] == "quick"
    assert chosen["fast"]["max_err_sigma_max"] == pytest.approx(0.08)  # not the 50 % rows


def test_errors_are_judged_against_the_converged_value_not_the_reference():
    rows = [dict(r, kind="ct") for r in _rows()]
    # the reference reads 0.3 % high against the quasi-static limit, known to 0.2 %
    bias = {"ct": {"bias": 0.003, "se": 0.002}}
    chosen = presets.select_presets(rows, reference_bias=bias)
    # slow: mean -0.1 % against the reference (se 0.5 %), so (0.999)(1.003) - 1 = +0.20 %
    # against the limit, se hypot(0.5 %, 0.999 x 0.2 %): bound 0.74 %
    slow = chosen["accurate"]
    assert slow["setting"] == "slow"
    mean, se = 0.999 * 1.003 - 1, math.hypot(0.005, 0.999 * 0.002)
    assert slow["mean_err_sigma_max"] == pytest.approx(mean)
    assert slow["se_err_sigma_max"] == pytest.approx(se)
    assert slow["err_bound_sigma_max"] == pytest.approx(mean + se)
    assert chosen["reference_bias"] == bias
    # a reference 0.8 % high, known to 0.3 %, is 1.1 % from the limit: no setting is
    # accurate (slow: 1.28 %), where against the reference itself slow would be
    far = {"ct": {"bias": 0.008, "se": 0.003}}
    with pytest.raises(InputError, match="no setting within 1%"):
        presets.select_presets(rows, reference_bias=far)
    assert presets.select_presets(rows)["accurate"]["setting"] == "slow"


def test_no_setting_within_tolerance_is_an_error():
    rows = [r for r in _rows() if r["setting"] in ("wild",)]
    with pytest.raises(InputError, match="no setting within 1%"):
        presets.select_presets(rows)


def test_shipped_presets_follow_from_the_shipped_table():
    path = presets.PRESETS_FILE
    table = ROOT / "benchmarks" / "trade" / "trade.csv"
    if not path.is_file() or not table.is_file():
        pytest.skip("trade study not run")
    doc = yaml.safe_load(path.read_text())
    import hashlib

    assert doc["table_sha256"] == hashlib.sha256(table.read_bytes()).hexdigest()
    study = yaml.safe_load((ROOT / "benchmarks" / "trade" / "config.yaml").read_text())
    kinds = study.get("preset_criterion_kinds", ["ct", "random"])
    with open(table) as fh:
        rows = []
        for r in csv.DictReader(fh):
            rows.append({"setting": r["setting"], "specimen": r["specimen"],
                         "dem": json.loads(r["dem"]), "selectable": r["selectable"] == "True",
                         "speedup": float(r["speedup"]), "wall_s": float(r["wall_s"]),
                         "quasi_static": r["quasi_static"] == "True", "kind": r["kind"],
                         "err_sigma_max": float(r["err_sigma_max"])})
    bias = {kind: {"bias": b["bias"], "se": b["se"]}
            for kind, b in doc.get("reference_bias_sigma_max", {}).items()}
    chosen = presets.select_presets(rows, kinds=kinds, reference_bias=bias)
    for name in presets.TOLERANCES:
        if chosen[name] is None:
            assert doc["presets"][name]["refuses"] == ["all"]
            continue
        assert doc["presets"][name]["dem"] == chosen[name]["dem"]
        assert doc["presets"][name]["refuses"] == chosen[name]["refuses"]
        assert doc["presets"][name]["measured"]["err_bound_sigma_max"] <= presets.TOLERANCES[name]


@pytest.fixture()
def preset_file(tmp_path, monkeypatch):
    path = tmp_path / "presets.yaml"
    chosen = {n: {"setting": n, "dem": {"dt_safety": s, "velocity_m_s": v}, "speedup": 1.0,
                  "max_err_sigma_max": 0.0, "err_bound_sigma_max": 0.0,
                  "mean_err_sigma_max": 0.0, "se_err_sigma_max": 0.0, "wall_s_mean": 1.0,
                  "specimens": 1, "refuses": [],
                  "kinds": {"ct": {"met": True, "err_bound": 0.0, "mean": 0.0, "se": 0.0,
                                   "speedup": 1.0, "n": 1}}}
              for n, s, v in (("accurate", 0.5, 0.02), ("balanced", 0.8, 0.05),
                              ("fast", 0.95, 0.1))}
    chosen["fast"]["refuses"] = ["random"]
    chosen["fast"]["kinds"]["random"] = {"met": False, "err_bound": 0.34, "mean": 0.3,
                                         "se": 0.04, "speedup": 19.0, "n": 5}
    chosen["balanced"] = None
    chosen["fast_meets_tenth"] = False
    table = tmp_path / "t.csv"
    table.write_text("x\n")
    presets.write_presets(chosen, table, path)
    monkeypatch.setattr(presets, "PRESETS_FILE", path)
    return path


def test_apply_preset_replaces_its_keys_only(preset_file):
    cfg = validate_config({"dem": {"damping": 0.2, "dt_safety": 0.7}})
    out = presets.apply_preset(cfg, "fast")
    assert out["dem"]["dt_safety"] == 0.95 and out["dem"]["velocity_m_s"] == 0.1
    assert out["dem"]["damping"] == 0.2 and out["dem"]["preset"] == "fast"
    assert cfg["dem"]["dt_safety"] == 0.7  # not changed in place
    assert presets.apply_preset(cfg) is cfg  # no preset: unchanged


@pytest.fixture(scope="module")
def specimen(tmp_path_factory):
    cfg = validate_config({})
    path = tmp_path_factory.mktemp("spec") / "specimen_D8.h5"
    write_specimen(path, lattice_disc(0.008, 0.5e-3, materials_from_config(cfg["material"]),
                                      jitter=0.02, seed=0))
    return path


def test_cli_preset_sets_the_step_and_rate(preset_file, specimen, tmp_path):
    cfg = tmp_path / "c.yaml"
    cfg.write_text(yaml.safe_dump({"dem": QUIET}))
    dts = {}
    for name in ("accurate", "fast"):
        out = tmp_path / f"{name}.h5"
        assert main(["simulate", str(specimen), "-o", str(out), "--config", str(cfg),
                     "--preset", name]) == 0
        with h5py.File(out) as h5:
            dts[name] = float(h5.attrs["dt"])
            params = json.loads(h5.attrs["parameters"])
        assert params["dem"]["preset"] == name
        assert params["dem"]["dt_safety"] == {"accurate": 0.5, "fast": 0.95}[name]
    # dt = safety x critical, the critical step being the same disc's
    assert dts["fast"] / dts["accurate"] == pytest.approx(0.95 / 0.5, rel=0.06)


def test_a_preset_refuses_the_kinds_it_does_not_keep_its_promise_on(preset_file):
    fast = validate_config({"dem": {"preset": "fast"}})
    presets.refused_kind(fast, "ct")  # kept on the CT discs
    with pytest.raises(InputError) as info:
        presets.refused_kind(fast, "random")
    message = str(info.value)
    assert "'fast'" in message and "random discs" in message and "34.0 %" in message
    with pytest.raises(InputError, match="these discs"):
        presets.refused_kind(validate_config({"dem": {"preset": "balanced"}}), None)
    presets.refused_kind(validate_config({}), "random")  # no preset: nothing to refuse


def test_cli_preset_that_keeps_no_promise_exits_2(preset_file, specimen, tmp_path, capsys):
    out = tmp_path / "s.h5"
    assert main(["simulate", str(specimen), "-o", str(out), "--preset", "balanced"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "balanced" in err[0] and "accurate" in err[0]
    assert not out.exists()


def test_cli_unknown_preset_exits_2(specimen, tmp_path, capsys):
    assert main(["simulate", str(specimen), "-o", str(tmp_path / "s.h5"), "--preset",
                 "turbo"]) == 2
    assert "turbo" in capsys.readouterr().err
    assert not (tmp_path / "s.h5").exists()


def _conv(specimen, tmp_path, velocity):
    cfg = tmp_path / f"c{velocity}.yaml"
    cfg.write_text(yaml.safe_dump({"dem": {**QUIET, "velocity_m_s": velocity}}))
    out = tmp_path / f"v{velocity}.h5"
    assert main(["simulate", str(specimen), "-o", str(out), "--config", str(cfg),
                 "--convergence-check"]) == 0
    result = json.loads(out.with_name(out.stem + ".convergence.json").read_text())
    with h5py.File(out) as h5:
        assert h5.attrs["convergence_change_sigma_max"] == pytest.approx(result["change"])
    return result


def test_convergence_guard_passes_a_quasi_static_rate(specimen, tmp_path):
    r = _conv(specimen, tmp_path, 0.05)
    assert r["ok"] and abs(r["change"]) < 0.01
    assert r["sigma_max_MPa"] > 0 and Path(r["half_rate_sim"]).is_file()
    assert r["change"] == pytest.approx(r["sigma_max_MPa"] / r["sigma_max_half_rate_MPa"] - 1)


def test_convergence_guard_flags_an_inertial_rate(specimen, tmp_path):
    r = _conv(specimen, tmp_path, 4.0)
    assert not r["ok"] and abs(r["change"]) > 0.01
    assert math.isfinite(r["change"])
