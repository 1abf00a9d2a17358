"""The report names each spare and the test it stands in for."""

from ctdem.config import defaults, validate_config
from ctdem.report.inputs import Specimen, fit_note, stand_ins


def _spec(name, D_mm, mode):
    metrics = {"specimen": name, "D_mm": D_mm, "complete": True, "stop_reason": "P below",
               "failure_mode": mode, "quasi_static": True, "sigma_max_MPa": 1.5}
    return Specimen(name, metrics)


def test_the_fit_note_names_the_spare_of_each_test_left_out():
    config = defaults()
    config["specimen"].update(diameters_mm=[30], replicates=3, spares=2)
    config = validate_config(config)
    specs = [_spec("D30_a000_s0", 30, "central_split"), _spec("D30_a060_s0", 30, "mixed"),
             _spec("D30_a120_s0", 30, "central_split"), _spec("D30_a060_s1", 30, "mixed"),
             _spec("D30_a060_s2", 30, "central_split")]
    spares = stand_ins(specs, config)
    assert spares == {"D30_a060_s0": "D30_a060_s1", "D30_a060_s1": "D30_a060_s2"}
    note = fit_note(specs, None, spares)
    assert "D30_a060_s0 (mixed), D30_a060_s1 (mixed)" in note
    assert note.endswith("Spares (specimen.spares) stand in for them: D30_a060_s1 for "
                         "D30_a060_s0, D30_a060_s2 for D30_a060_s1.")
    # a spare that was planned but is not among the report's specimens is not named
    assert stand_ins(specs[:4], config) == {"D30_a060_s0": "D30_a060_s1"}
    # without spares in the configuration, none
    config["specimen"]["spares"] = 0
    assert stand_ins(specs, config) == {}
