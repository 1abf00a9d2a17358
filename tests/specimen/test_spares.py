"""Spares: which tests they replace, where they are cut, in which order, and their names."""

import pytest

from ctdem.config import defaults, validate_config
from ctdem.errors import InputError
from ctdem.formats.spares import read_spares, write_spares
from ctdem.specimen.replicates import Replicate
from ctdem.specimen.spares import find_specimen, plan_spares, replaced_by, seed_floor


def _config(pack_seed=0, **spec):
    config = defaults()
    config["specimen"].update(spec)
    config["pack"]["seed"] = pack_seed
    return validate_config(config)


SAMPLE = dict(diameters_mm=[30, 45], replicates=3, spares=2)  # axes 0, 60, 120 degrees


def _all(names, verdict=True):
    return {name: verdict for name in names}


def test_a_test_the_fit_leaves_out_gets_a_spare_at_its_axis_from_the_next_seed():
    config = _config(**SAMPLE)
    verdicts = {**_all(["D30_a000_s0", "D30_a120_s0", "D45_a000_s0", "D45_a120_s0"]),
                "D30_a060_s0": False, "D45_a060_s0": False}
    assert plan_spares(config, verdicts) == ["D30_a060_s1", "D45_a060_s1"]
    assert replaced_by(config, verdicts) == {"D30_a060_s0": "D30_a060_s1",
                                             "D45_a060_s0": "D45_a060_s1"}
    # every test taken: no spare
    assert plan_spares(config, _all(["D30_a000_s0", "D30_a060_s0", "D30_a120_s0"])) == []


def test_a_round_waits_for_every_verdict_of_the_round_before():
    config = _config(**SAMPLE)
    replicates = {"D30_a000_s0": False, "D30_a060_s0": True}  # D30_a120_s0 still running
    assert plan_spares(config, replicates) == []
    replicates["D30_a120_s0"] = False
    round_1 = ["D30_a000_s1", "D30_a120_s1"]
    assert plan_spares(config, replicates) == round_1
    # one spare judged and left out, the other not judged: no round 2 yet
    assert plan_spares(config, {**replicates, "D30_a000_s1": False}) == round_1
    # both judged: the first budget of 2 is spent in round 1, so round 2 has none
    assert plan_spares(config, {**replicates, **_all(round_1, False)}) == round_1


def test_the_spares_of_a_diameter_are_spent_round_by_round_in_replicate_order():
    config = _config(**{**SAMPLE, "spares": 3})
    verdicts = {"D30_a000_s0": False, "D30_a060_s0": False, "D30_a120_s0": True}
    assert plan_spares(config, verdicts) == ["D30_a000_s1", "D30_a060_s1"]
    verdicts.update({"D30_a000_s1": True, "D30_a060_s1": False})
    assert plan_spares(config, verdicts) == ["D30_a000_s1", "D30_a060_s1", "D30_a060_s2"]
    verdicts["D30_a060_s2"] = False  # the third spare is the last: nothing after it
    assert plan_spares(config, verdicts)[-1] == "D30_a060_s2"
    assert len(plan_spares(config, verdicts)) == 3
    assert replaced_by(config, verdicts) == {"D30_a000_s0": "D30_a000_s1",
                                             "D30_a060_s0": "D30_a060_s1",
                                             "D30_a060_s1": "D30_a060_s2"}
    # more tests left out than spares: the first ones in replicate order get them
    config_1 = _config(**{**SAMPLE, "spares": 1})
    assert plan_spares(config_1, _all(["D30_a000_s0", "D30_a060_s0", "D30_a120_s0"],
                                      False)) == ["D30_a000_s1"]


def test_spares_take_seeds_above_every_configured_one_and_never_a_name_twice():
    # three replicates at one axis from seeds 4, 7, 5: spares from seed 8 up, one each
    config = _config(diameters_mm=[20], replicates=3, replicate_seeds=[4, 7, 5], spares=3)
    assert seed_floor(config) == 7
    names = ["D20_a000_s4", "D20_a000_s7", "D20_a000_s5"]
    assert plan_spares(config, _all(names, False)) == ["D20_a000_s8", "D20_a000_s9",
                                                       "D20_a000_s10"]
    # a pack seed above the replicates' also bounds them
    assert seed_floor(_config(pack_seed=12, **SAMPLE)) == 12
    assert plan_spares(_config(pack_seed=12, **SAMPLE),
                       {"D30_a000_s12": False, "D30_a060_s12": True,
                        "D30_a120_s12": True}) == ["D30_a000_s13"]


def test_a_single_plain_specimen_has_a_spare_too():
    config = _config(diameters_mm=[45], replicates=1, spares=1)
    assert plan_spares(config, {"D45": False}) == ["D45_a000_s1"]
    assert find_specimen(config, "D45_a000_s1") == Replicate(45.0, 0.0, None, 1, 0)


def test_find_specimen_knows_the_replicates_and_the_spares_it_could_plan():
    config = _config(**SAMPLE)
    assert find_specimen(config, "D45_a060_s0") == Replicate(45.0, 60.0, None, 0, 1)
    assert find_specimen(config, "D45_a060_s2") == Replicate(45.0, 60.0, None, 2, 1)
    for name in ("D45_a060_s3", "D45_a090_s1", "D38_a060_s1", "nonsense"):
        with pytest.raises(InputError, match="not a specimen of the configuration.*spare"):
            find_specimen(config, name)
    with pytest.raises(InputError, match="not a specimen") as raised:
        find_specimen(_config(**{**SAMPLE, "spares": 0}), "D45_a060_s1")
    assert "spare" not in str(raised.value)


def test_a_round_file_round_trips_and_a_broken_one_says_how_to_mend_it(tmp_path):
    path = tmp_path / "spares" / "round1.json"
    write_spares(path, 1, [("D30_a060_s0", "D30_a060_s1")])
    assert read_spares(path) == {"round": 1, "spares": ["D30_a060_s1"],
                                 "replaces": {"D30_a060_s1": "D30_a060_s0"}}
    assert list(path.parent.iterdir()) == [path]  # no temporary file left
    path.write_text("[1, 2]")
    with pytest.raises(InputError, match="round1.json.*not a round of spares.*rerun"):
        read_spares(path)
    path.write_text("{")
    with pytest.raises(InputError, match="cannot be read"):
        read_spares(path)
