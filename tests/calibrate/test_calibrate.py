"""ctdem calibrate: parameters recovered from their own response; bad targets exit 2.

Scenes: the 9 x 36 mm triangular lattice of 1 mm spheres (370) for the recovery of E_c, T and C
and for the exits, a random packing of 414 spheres (10 x 40 mm, 0.6-1.2 mm matrix and 2-3 mm
aggregates) for E_c and T; each test set runs in about a second after compile.
"""

import math

import pytest
import yaml

from ctdem.calibrate import calibrate, respond, specimen_rectangle, triangular_elastic_constants
from ctdem.calibrate.search import plan
from ctdem.cli import main
from ctdem.config import load_config
from ctdem.errors import InputError
from ctdem.formats.calibration import read_calibration

GRADING = [{"d_min_mm": 0.6, "d_max_mm": 1.2, "percent": 70.0},
           {"d_min_mm": 2.0, "d_max_mm": 3.0, "percent": 30.0}]
#: the parameter set to recover, C/T = 1.5 (at the default C/T = 5.6 the lattice's compression
#: fails by bond tension too, and f_c does not feel C)
KNOWN = {"matrix_E_GPa": 20.0, "itz_E_GPa": 16.0, "matrix_T_MPa": 30.0, "itz_T_MPa": 24.0,
         "matrix_C_MPa": 45.0, "itz_C_MPa": 36.0}
LATTICE = {"source": "lattice", "width_mm": 9.0, "height_mm": 36.0, "steps_to_peak": 5000}


def test_a_known_parameter_set_is_recovered_from_its_own_response():
    """E_c, T and C come back within 3 % from E, f_t and f_c measured at them, on the lattice.

    E_c follows from E (E is proportional to E_c) and T from f_t once C/T is found; on the
    lattice f_c is a smooth function of C (its first slip), so C/T is found to the tolerance
    (measured: E_c +0.07 %, T and C to 1e-4, in 5 test sets).
    """
    base = {"calibrate": LATTICE}
    known = load_config(None, dict(base, material=KNOWN))
    rect = specimen_rectangle(known)
    response = respond(rect, known, steps_to_peak=LATTICE["steps_to_peak"])
    targets = {key: response[key] for key in ("E_Pa", "f_t_Pa", "f_c_Pa")}
    start = load_config(None, base)  # E_c 15 GPa, T 25 MPa, C 140 MPa
    found = calibrate(rect, start, targets, tolerance=0.005,
                      steps_to_peak=LATTICE["steps_to_peak"])
    for name, value in KNOWN.items():
        assert found["material"][name] == pytest.approx(value, rel=0.03), name
    assert len(found["history"]) <= 12
    assert all(abs(m) <= 0.005 for m in found["misfit"].values())


def test_E_c_and_T_are_recovered_on_a_random_packing():
    """On a random packing of 414 spheres (10 x 40 mm) E_c and T come back within 3 % from E
    and f_t: both follow from exact scalings. C is not asked for there: the compression peak
    of a few hundred spheres is chaotic at the per-cent level (at C/T = 1.5, E_c and T fixed,
    f_c went from 7.02 to 8.28 MPa between C = 47.0 and 47.4 MPa, and E_c 20.000 against
    20.005 GPa moved it by 3 %), so no f_c tolerance below that scatter is met reliably."""
    base = {"calibrate": {"source": "random", "width_mm": 10.0, "height_mm": 40.0,
                          "steps_to_peak": 20000}, "pack": {"random": {"grading": GRADING}}}
    known = load_config(None, dict(base, material=KNOWN))
    rect = specimen_rectangle(known)
    response = respond(rect, known, steps_to_peak=20000)
    targets = {key: response[key] for key in ("E_Pa", "f_t_Pa")}
    start = load_config(None, base)
    found = calibrate(rect, start, targets, tolerance=0.005, steps_to_peak=20000)
    for name in ("matrix_E_GPa", "itz_E_GPa", "matrix_T_MPa", "itz_T_MPa"):
        assert found["material"][name] == pytest.approx(KNOWN[name], rel=0.03), name
    assert found["material"]["matrix_C_MPa"] / found["material"]["matrix_T_MPa"] == \
        pytest.approx(140.0 / 25.0)  # a single strength target scales C with T
    assert all(abs(m) <= 0.005 for m in found["misfit"].values())


def test_the_calibration_file_is_a_config_and_meets_the_lattice_closed_form(tmp_path):
    """An E target on the lattice: E_c = E / (E per unit E_c of the closed form), within 2 %
    (the lattice's measured E is within 2 % of its closed form, test_lattice.py)."""
    out = tmp_path / "calibration.yaml"
    config = tmp_path / "c.yaml"
    config.write_text(yaml.safe_dump({"calibrate": LATTICE}))
    assert main(["calibrate", "--lattice", "--E-GPa", "20", "--config", str(config),
                 "-o", str(out)]) == 0
    material, record = read_calibration(out)
    loaded = load_config(out)  # the file is a configuration as it is
    assert loaded["material"] == material
    r = 0.5e-3
    per_e_c = triangular_elastic_constants(1e9 * r, 0.2e9 * r, 2 * r)["E_Pa"]  # E_c = 1 GPa
    assert material["matrix_E_GPa"] == pytest.approx(20e9 / per_e_c, rel=0.02)
    assert material["itz_E_GPa"] / material["matrix_E_GPa"] == pytest.approx(12.0 / 15.0)
    assert record["measured"]["E_Pa"] == pytest.approx(20e9, rel=0.01)
    assert record["how"]["E_Pa"]["test"] == "compression"
    assert record["parameters"] == ["matrix_E_GPa"]
    assert [h["test"] for h in record["history"]] == list(range(1, len(record["history"]) + 1))


def _fails(tmp_path, capsys, *args, calibrate=None):
    out = tmp_path / "calibration.yaml"
    config = tmp_path / "c.yaml"
    config.write_text(yaml.safe_dump({"calibrate": dict(LATTICE, **(calibrate or {}))}))
    code = main(["calibrate", "--lattice", *args, "--config", str(config), "-o", str(out)])
    err = capsys.readouterr().err
    assert code == 2
    assert not out.exists() and not list(tmp_path.glob(".calibration*"))
    errors = [line for line in err.splitlines() if line.startswith("ctdem calibrate: error:")]
    assert len(errors) == 1 and err.rstrip().endswith(errors[0])
    return errors[0], err


def test_a_nu_target_beyond_the_lattices_range_exits_2(tmp_path, capsys):
    """A triangular lattice's nu = (1 - a)/(3 + a) stays below 1/3 for every ks/kn = a."""
    line, _ = _fails(tmp_path, capsys, "--nu", "0.4")
    assert "calibrate.targets.nu: 0.4 is out of reach" in line and "give a nu target" in line


@pytest.mark.parametrize("size, words", [({"width_mm": 5.0}, "too small for a virtual test"),
                                         ({"height_mm": 24.0}, "grips")])
def test_a_specimen_too_small_for_a_virtual_test_exits_2(tmp_path, capsys, size, words):
    line, _ = _fails(tmp_path, capsys, "--E-GPa", "20", calibrate=size)
    assert words in line


def test_no_convergence_in_the_iteration_limit_exits_2_after_logging_every_test(tmp_path,
                                                                                 capsys,
                                                                                 caplog):
    caplog.set_level("INFO", logger="ctdem.calibrate")
    line, _ = _fails(tmp_path, capsys, "--E-GPa", "20", calibrate={"max_iterations": 1})
    assert "did not converge in 1 virtual tests" in line and "max_iterations" in line
    tried = [r.getMessage() for r in caplog.records if "calibrate test" in r.getMessage()]
    assert len(tried) == 1
    assert tried[0].startswith("calibrate test 1: E_c 15 GPa") and "misfit E" in tried[0]


@pytest.mark.parametrize("targets, parameters, words", [
    ({}, None, "no target given"),
    ({"E_Pa": 1e10}, ["matrix_T_MPa"], "matrix_E_GPa is not listed"),
    ({"E_Pa": 1e10}, ["matrix_E_GPa", "nu"], "no target moves nu"),
])
def test_targets_and_parameters_must_pair(targets, parameters, words):
    with pytest.raises(InputError, match=words):
        plan(targets, parameters)


def test_a_single_strength_target_moves_t_and_c_together():
    assert plan({"f_t_Pa": 3e6}, None) == ["matrix_T_MPa", "matrix_C_MPa"]
    assert plan({"f_t_Pa": 3e6}, ["matrix_T_MPa"]) == ["matrix_T_MPa"]
    assert math.isclose(len(plan({"E_Pa": 1, "nu": 0.2, "f_t_Pa": 1, "f_c_Pa": 1}, None)), 4)


def test_a_search_that_reaches_a_parameters_bound_is_not_refused_there():
    """C alone for an f_c target whose root lies just below C's bound: the search evaluates
    the bound, exp(log(1e4)), which is one ulp above 1e4 and was refused as out of bounds."""
    from ctdem.calibrate import search

    hi = search.PARAMETER_BOUNDS["matrix_C_MPa"][1]
    material = dict(load_config(None)["material"])
    target = 60e6

    def f_c(m):  # a response that needs C near its bound: f_c = 60 MPa at C = 0.98 hi
        return target * (m["matrix_C_MPa"] / (0.98 * hi)) ** 0.25

    def run_at(m):
        res = {"f_c_Pa": f_c(m)}
        search._rescale(m, res, {"f_c_Pa": target}, ["matrix_C_MPa"], "test", 0.01)  # bounds
        return res

    state = {"material": material, "res": {"f_c_Pa": f_c(material)}}
    search._search_single(state, run_at, "f_c_Pa", target, 0.01, "test")
    assert f_c(state["material"]) == pytest.approx(target, rel=0.01)
    assert state["material"]["matrix_C_MPa"] <= hi


def test_a_parameter_the_response_barely_feels_is_named(caplog):
    """f_c proportional to C^0.03 (as f_c on the random packing at C/T 5.6: 0.3 % for C from
    100 to 168 MPa): the search for C logs that f_c fixes it only loosely; f_c proportional to
    C^0.5 logs nothing."""
    from ctdem.calibrate import search

    target = 30e6
    for exponent, warned in ((0.03, True), (0.5, False)):
        material = dict(load_config(None)["material"])  # C 140 MPa

        def f_c(m):
            return target * (m["matrix_C_MPa"] / 100.0) ** exponent  # root at C = 100 MPa

        state = {"material": material, "res": {"f_c_Pa": f_c(material)}}
        caplog.clear()
        search._search_single(state, lambda m: {"f_c_Pa": f_c(m)}, "f_c_Pa", target, 0.001,
                              "test")
        assert f_c(state["material"]) == pytest.approx(target, rel=0.001)
        lines = [r.getMessage() for r in caplog.records if "barely feels" in r.getMessage()]
        assert bool(lines) == warned
        if warned:
            assert lines[0].startswith("calibrate: f_c barely feels material.matrix_C_MPa here")
            assert "elasticity 0.03" in lines[0]
