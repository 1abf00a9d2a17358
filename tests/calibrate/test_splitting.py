"""A splitting-strength target: T recovered from the splitting strength of the study's own
disc, and the targets a disc cannot meet refused with exit 2.

The disc: D = 20 mm of a random 0.6-1.2 mm matrix with 2-3 mm aggregates (about 300
spheres), under the default bearing strips and CMOD control; a test runs in about a second
after compile.
"""

import pytest
import yaml

import ctdem.calibrate
from ctdem.analysis.failure import MODES
from ctdem.calibrate.splitting import split, splitting_disc
from ctdem.cli import main
from ctdem.config import load_config
from ctdem.formats.calibration import read_calibration

GRADING = [{"d_min_mm": 0.6, "d_max_mm": 1.2, "percent": 70.0},
           {"d_min_mm": 2.0, "d_max_mm": 3.0, "percent": 30.0}]
BASE = {"calibrate": {"source": "random", "width_mm": 10.0, "height_mm": 40.0,
                      "steps_to_peak": 20000, "disc_diameter_mm": 20.0},
        "pack": {"random": {"grading": GRADING}}}
#: the parameter set to recover: T and C at the start's C/T (5.6), which a single strength
#: target keeps
KNOWN = {"matrix_T_MPa": 30.0, "itz_T_MPa": 24.0, "matrix_C_MPa": 168.0, "itz_C_MPa": 134.4}


def test_a_known_T_is_recovered_from_its_own_splitting_strength(tmp_path):
    """T (and C at its ratio) come back within 3 % from the f_st measured at them; the
    record says how f_st was measured, on which disc, and the work files are gone."""
    known = load_config(None, dict(BASE, material=KNOWN))
    (tmp_path / "known").mkdir()
    measured = split(splitting_disc(known, None, tmp_path / "known"), known, 0)
    assert measured["complete"] and measured["f_st_Pa"] > 0
    target = {"targets": {"f_st_MPa": measured["f_st_Pa"] / 1e6}, "tolerance": 0.005}
    start = load_config(None, dict(BASE, calibrate=dict(BASE["calibrate"], **target)))
    out = tmp_path / "calibration.yaml"
    found = ctdem.calibrate.run(None, out, start)  # from T 25, C 140 MPa
    for name, value in KNOWN.items():
        assert found["material"][name] == pytest.approx(value, rel=0.03), name
    assert found["parameters"] == ["matrix_T_MPa", "matrix_C_MPa"]
    material, record = read_calibration(out)
    assert material["matrix_T_MPa"] == found["material"]["matrix_T_MPa"]
    assert abs(record["misfit"]["f_st_Pa"]) <= 0.005
    assert record["how"]["f_st_Pa"]["test"] == "splitting"
    disc = record["tests"]["splitting"]
    assert disc["diameter_m"] == 0.02 and disc["failure_mode"] in MODES and disc["complete"]
    assert "f_t_Pa" in record["measured"]  # the tension test runs beside it
    assert sorted(p.name for p in tmp_path.iterdir()) == ["calibration.yaml", "known"]


@pytest.mark.parametrize("args, words", [
    (["--lattice", "--f-st-MPa", "3"], "the lattice source has no disc to split"),
    (["--random", "--f-st-MPa", "3", "--f-t-MPa", "2"], "f_t_MPa and f_st_MPa are both given"),
])
def test_a_splitting_target_the_disc_cannot_meet_exits_2(tmp_path, capsys, args, words):
    out = tmp_path / "calibration.yaml"
    config = tmp_path / "c.yaml"
    config.write_text(yaml.safe_dump(BASE))
    assert main(["calibrate", *args, "--config", str(config), "-o", str(out)]) == 2
    errors = [line for line in capsys.readouterr().err.splitlines()
              if line.startswith("ctdem calibrate: error:")]
    assert len(errors) == 1 and words in errors[0] and "calibrate.targets" in errors[0]
    assert not out.exists()
