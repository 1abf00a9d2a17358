"""`ctdem analyze` end to end on synthetic sim.h5 files with known answers."""

import json
import math

import h5py
import numpy as np
import pytest

import ctdem.analysis
from ctdem.cli import main
from ctdem.config import defaults
from ctdem.errors import InputError
from ctdem.formats.metrics import load_metrics_row
from ctdem.formats.sim import load_sim
from simfactory import BAND_FRACTIONS, make_sim


@pytest.fixture(scope="module")
def sims(tmp_path_factory):
    root = tmp_path_factory.mktemp("sims")
    quasi = make_sim(root / "d50.h5", D_mm=50.0, P_max=400.0, fpz_width_mm=3.9)
    snap = make_sim(root / "d100.h5", D_mm=100.0, P_max=650.0, snap_back=True,
                    fpz_width_mm=4.5, crack_x_mm=2.0, seed=3)
    return quasi, snap


@pytest.mark.parametrize("which", [0, 1])
def test_metrics_match_the_constructed_answers(sims, tmp_path, which):
    known = sims[which]
    out = tmp_path / "metrics.json"
    m = ctdem.analysis.run(known["path"], out, defaults())
    assert m["D_mm"] == pytest.approx(known["D_mm"])
    assert m["particles"] == known["particles"]
    assert m["sigma_max_MPa"] == pytest.approx(known["sigma_max_MPa"], rel=1e-9)
    assert m["v_over_D_peak"] == pytest.approx(known["v_over_D_peak"], rel=1e-9)
    assert m["cmod_peak_mm"] == pytest.approx(known["cmod_peak_mm"], rel=1e-9)
    assert m["alpha_deg"] == pytest.approx(known["alpha_deg"], abs=1e-6)
    assert m["snap_back"] is known["snap_back"]
    assert m["fpz_width_mm"] == pytest.approx(known["fpz_width_mm"], abs=0.1)
    for key, count in known["broken"].items():
        assert m["broken_bonds_by"][key] == count
    before = sum(v for k, v in known["broken"].items() if k.endswith("_peak"))
    assert m["broken_bonds_peak"] == before
    assert m["coordination_start"] > m["coordination_peak"] > m["coordination_end"]
    shares = m["energy_shares_peak"]
    assert shares["elastic"] + shares["damping"] + shares["removed"] + shares["friction"] \
        + shares["kinetic"] + shares["residual"] == pytest.approx(1.0, abs=1e-9)
    assert m["energy_split_mismatch"] < 1e-12
    assert m["energy_residual_end"] == pytest.approx(0.002, rel=1e-6)
    # Crack opening at the end is the constructed jump; sliding is 0.15 of it.
    end = m["crack_displacements"]["end"]
    assert end["normal_mm"] == pytest.approx(known["jump_end_mm"], rel=1e-6)
    assert end["tangential_mm"] == pytest.approx(0.15 * known["jump_end_mm"], rel=1e-6)
    assert m["forces_peak"]["max_compressive_N"] < m["P_max_N"]  # loader contacts left out
    # The written files: JSON with no NaN tokens, one CSV row with the same numbers.
    text = out.read_text()
    assert "NaN" not in text
    assert json.loads(text)["sigma_max_MPa"] == pytest.approx(m["sigma_max_MPa"])
    row = load_metrics_row(out.with_suffix(".csv"))
    assert float(row["alpha_deg"]) == pytest.approx(m["alpha_deg"])
    assert float(row["energy_shares_peak_elastic"]) == pytest.approx(shares["elastic"])


@pytest.mark.parametrize("theta_deg", [25.0, -20.0])
def test_an_inclined_crack_is_measured_along_its_broken_bonds(sims, tmp_path, theta_deg):
    """A 1.5 mm zone crossing the mid-height strip at theta, its bonds broken along it
    (spheres of 1 mm, as the sample's mortar): the FPZ is measured along the bonds'
    inclination and has the width built in, where a vertical ramp sees it spread over the
    3.6-4.7 mm it travels across the strip; a vertical crack keeps a vertical zone."""
    known = make_sim(tmp_path / "inclined.h5", D_mm=50.0, fpz_width_mm=1.5, crack_x_mm=1.0,
                     crack_theta_deg=theta_deg, r_mm=0.5, seed=5)
    m = ctdem.analysis.run(known["path"], tmp_path / "m.json", defaults())
    assert m["fpz"]["bonds_inclination_deg"] == pytest.approx(theta_deg, abs=2.0)
    assert m["fpz"]["inclination_deg"] == pytest.approx(theta_deg, abs=1.0)
    assert m["fpz_width_mm"] == pytest.approx(1.5, abs=0.15)
    assert m["fpz"]["centre_mm"] == pytest.approx(1.0, abs=0.15)
    assert m["failure"]["opening_centre_mm"] == pytest.approx(1.0, abs=0.15)
    end = m["crack_displacements"]["end"]
    assert end["tangential_mm"] == pytest.approx(0.15 * end["normal_mm"], rel=0.02)
    vertical = ctdem.analysis.run(sims[0]["path"], tmp_path / "v.json", defaults())
    assert vertical["fpz"]["inclination_deg"] == 0.0


def test_absorbed_released_follow_the_band_fractions(sims, tmp_path):
    known = sims[0]
    m = ctdem.analysis.run(known["path"], tmp_path / "m.json", defaults())
    sim = load_sim(known["path"])
    k = known["states"]["peak"]
    absorbed = sum(BAND_FRACTIONS[t] * sim.energy[t][k] for t in BAND_FRACTIONS)
    released = sum((1 - BAND_FRACTIONS[t]) * sim.energy[t][k] for t in BAND_FRACTIONS)
    ar = m["energy_absorbed_released_peak"]
    assert ar["absorbed_J"] == pytest.approx(absorbed, rel=1e-9)
    assert ar["ratio"] == pytest.approx(absorbed / released, rel=1e-9)


def test_thickness_from_config_overrides_the_file(sims, tmp_path):
    config = defaults()
    config["analysis"]["thickness_mm"] = 2.0
    m = ctdem.analysis.run(sims[0]["path"], tmp_path / "m.json", config)
    assert m["sigma_max_MPa"] == pytest.approx(sims[0]["sigma_max_MPa"] / 2.0)


def test_cli_writes_json_and_csv(sims, tmp_path):
    out = tmp_path / "D50" / "metrics.json"
    assert main(["analyze", str(sims[0]["path"]), "-o", str(out)]) == 0
    assert out.is_file() and out.with_suffix(".csv").is_file()
    assert json.loads(out.read_text())["sim_file"].endswith("d50.h5")


def test_bad_input_exits_2_and_writes_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.h5"
    with h5py.File(bad, "w") as h5:
        h5.attrs["diameter_m"] = 0.05
        h5.attrs["thickness_m"] = 0.001
        h5["series/P"] = np.zeros(5)
    out = tmp_path / "metrics.json"
    assert main(["analyze", str(bad), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert "bad.h5" in err and "/series/step" in err and "dataset missing" in err
    assert not out.exists() and not out.with_suffix(".csv").exists()


def test_wrong_units_and_bad_window_are_input_errors(sims, tmp_path):
    src = sims[0]["path"]
    copy = tmp_path / "mm.h5"
    copy.write_bytes(src.read_bytes())
    with h5py.File(copy, "a") as h5:
        h5["series/cmod"].attrs["units"] = "mm"
    with pytest.raises(InputError, match="/series/cmod.*expected 'm'"):
        load_sim(copy)
    config = defaults()
    config["analysis"].update(alpha_lower=0.9, alpha_upper=0.8)
    with pytest.raises(InputError, match="alpha_lower"):
        ctdem.analysis.run(src, tmp_path / "m.json", config)
    assert not (tmp_path / "m.json").exists()


def test_missing_optional_groups_give_nan_not_a_crash(sims, tmp_path):
    copy = tmp_path / "lean.h5"
    copy.write_bytes(sims[0]["path"].read_bytes())
    with h5py.File(copy, "a") as h5:
        for group in ("snapshots", "series/energy", "series/energy_band", "series/energy_rest"):
            del h5[group]
    m = ctdem.analysis.run(copy, tmp_path / "m.json", defaults())
    assert math.isnan(m["fpz_width_mm"]) and m["energy_shares_peak"] == {}
    assert m["sigma_max_MPa"] == pytest.approx(sims[0]["sigma_max_MPa"])
    assert json.loads((tmp_path / "m.json").read_text())["fpz_width_mm"] is None


@pytest.mark.parametrize("verdict", [True, False, None])
def test_the_guards_quasi_static_verdict_is_carried_into_the_metrics(tmp_path, verdict):
    sim = tmp_path / "sim.h5"
    make_sim(sim)
    if verdict is not None:
        with h5py.File(sim, "a") as h5:
            h5.attrs["quasi_static"] = verdict
            h5.attrs["kinetic_share_loading"] = 0.072
    metrics = ctdem.analysis.run(sim, tmp_path / "metrics.json", defaults())
    assert metrics["quasi_static"] is verdict
    share = metrics["kinetic_share_loading"]
    assert share == 0.072 if verdict is not None else math.isnan(share)
