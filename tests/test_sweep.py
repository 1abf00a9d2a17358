"""Sweeps: the points of presets x material sets, each point's configuration, the limit."""

import pytest
import yaml

import ctdem.sweep
from ctdem.config import validate_config
from ctdem.errors import InputError
from ctdem.specimen.replicates import specimen_names
from ctdem.sweep import check_sweep, point_config, points, specimen_config


def _config(**sweep):
    return validate_config({"specimen": {"diameters_mm": [30, 45], "replicates": 3},
                            "sweep": sweep})


def test_without_presets_or_material_sets_there_are_no_points():
    config = _config(diameters_mm=[20], replicates=2)
    assert points(config) == [] and check_sweep(config, 1) == []
    assert specimen_names(specimen_config(config)) == ["D20_a000_s0", "D20_a090_s0"]
    assert specimen_names(specimen_config(_config())) == specimen_names(_config())


def test_a_sweeps_points_test_the_same_specimens_so_they_take_no_spares():
    spares = {"specimen": {"diameters_mm": [30], "replicates": 2, "spares": 2}}
    with_points = validate_config({**spares, "sweep": {"presets": ["fast"]}})
    assert specimen_config(with_points)["specimen"]["spares"] == 0
    assert with_points["specimen"]["spares"] == 2  # the configuration itself is left alone
    without = validate_config({**spares, "sweep": {"replicates": 3}})
    assert specimen_config(without)["specimen"]["spares"] == 2


def test_points_are_every_combination_the_last_column_fastest():
    config = _config(presets=["fast", "none"], material_sets={"paper": {}, "weak": {}})
    assert points(config) == [{"preset": "fast", "material": "paper"},
                              {"preset": "fast", "material": "weak"},
                              {"preset": "none", "material": "paper"},
                              {"preset": "none", "material": "weak"}]
    assert points(_config(material_sets={"weak": {}})) == [{"material": "weak"}]


def test_a_point_sets_its_preset_and_its_material_set_over_the_configured_material():
    config = _config(presets=["fast", "none"], material_sets={"weak": {"itz_T_MPa": 10.0}})
    weak = point_config(config, {"preset": "fast", "material": "weak"})
    assert weak["dem"]["preset"] == "fast"
    assert weak["material"]["itz_T_MPa"] == 10.0
    assert weak["material"]["matrix_T_MPa"] == config["material"]["matrix_T_MPa"]
    assert point_config(config, {"preset": "none"})["dem"]["preset"] is None
    assert config["dem"]["preset"] is None and config["material"]["itz_T_MPa"] != 10.0  # kept
    assert [c["dem"]["preset"] for c in check_sweep(config, 1)] == ["fast", None]


def test_a_preset_that_does_not_keep_its_promise_on_ct_discs_is_refused(tmp_path, monkeypatch):
    presets = tmp_path / "presets.yaml"
    presets.write_text(yaml.safe_dump({"presets": {
        "fast": {"dem": {"velocity_m_s": 0.2}, "refuses": ["random"]},
        "balanced": {"dem": {}, "refuses": ["all"]},
        "accurate": {"dem": {"velocity_m_s": 0.4}, "refuses": ["ct"]}}}))
    monkeypatch.setattr(ctdem.sweep, "PRESETS_FILE", presets)
    assert len(check_sweep(_config(presets=["fast"]), 1)) == 1  # refuses random discs only
    for name in ("balanced", "accurate"):
        with pytest.raises(InputError) as caught:
            check_sweep(_config(presets=[name]), 1, source="sweep.yaml")
        assert (caught.value.path, caught.value.field) == ("sweep.yaml", "sweep.presets")
        assert repr(name) in caught.value.problem and "CT discs" in caught.value.problem


@pytest.mark.parametrize("material_set, field", [
    ({"itz_T_MPa": -1.0}, "sweep.material_sets.weak.itz_T_MPa"),
    ({"itz_strength": 1.0}, "sweep.material_sets.weak"),
])
def test_a_material_set_that_is_no_material_section_is_refused_by_its_key(material_set, field):
    config = _config(material_sets={"weak": material_set})
    with pytest.raises(InputError) as caught:
        check_sweep(config, 1, source="sweep.yaml")
    assert (caught.value.path, caught.value.field) == ("sweep.yaml", field)


def test_a_sweep_above_its_limit_is_refused_naming_each_factor():
    config = _config(diameters_mm=[20, 30, 40], replicates=4, presets=["fast", "accurate"],
                     material_sets={"a": {}, "b": {}, "c": {}}, max_simulations=143)
    assert len(check_sweep(dict(config, sweep={**config["sweep"], "max_simulations": 144}),
                           2)) == 6  # 2 samples x 12 specimens x 6 points: at the limit
    with pytest.raises(InputError) as caught:
        check_sweep(config, 2, source="sweep.yaml")
    error = caught.value
    assert (error.path, error.field) == ("sweep.yaml", "sweep.max_simulations")
    assert error.problem == ("2 samples x 12 specimens x 2 presets x 3 material sets = 144 "
                             "simulations, above the limit 143")
    assert "raise sweep.max_simulations" in error.fix


@pytest.mark.parametrize("sweep", [{"presets": ["slow"]}, {"presets": []},
                                   {"material_sets": {"a/b": {}}}, {"max_simulations": 0}])
def test_the_schema_refuses_a_malformed_sweep_block(sweep):
    with pytest.raises(InputError, match="sweep"):
        _config(**sweep)


def test_a_sweep_is_refused_over_samples_with_their_own_config_files():
    swept = validate_config({"sweep": {"presets": ["fast", "accurate"]}})
    samples = {"a": {"config": None}, "b": {"config": "config/paper/random.yaml"}}
    with pytest.raises(InputError, match="sample b has its own config file"):
        ctdem.sweep.check_sample_configs(swept, samples)
    ctdem.sweep.check_sample_configs(validate_config({}), samples)  # no sweep: allowed
    ctdem.sweep.check_sample_configs(swept, {"a": {"config": None}})  # no own file: allowed
