"""A sample's own configuration file, merged over the study's (the samples sheet's config)."""

import pytest

from ctdem.config import STUDY_KEYS, defaults, load_config, overlay_config
from ctdem.errors import InputError


def test_a_sample_file_replaces_its_keys_and_keeps_the_studys_others(tmp_path):
    study = load_config("config/paper.yaml")
    path = tmp_path / "random.yaml"
    path.write_text("specimen: {diameters_mm: [74, 100], loading: plates}\n"
                    "material: {matrix_T_MPa: 40.0}\n")
    own = overlay_config(study, path)
    assert own["specimen"]["diameters_mm"] == [74, 100]  # a list is replaced, not merged
    assert own["specimen"]["loading"] == "plates"
    assert own["specimen"]["cmod_gauge_mm"] == study["specimen"]["cmod_gauge_mm"]
    assert own["material"]["matrix_T_MPa"] == 40.0
    assert own["material"]["matrix_E_GPa"] == study["material"]["matrix_E_GPa"]
    assert study["specimen"]["loading"] == "strips"  # the study's own is left as it was


@pytest.mark.parametrize("text, field, words", [
    ("sweep: {presets: [fast]}\n", "sweep", "the study's key"),
    ("specimen: {loading: hammer}\n", "specimen.loading", "is not one of"),
    ("- a list\n", None, "top level is not a mapping"),
])
def test_a_bad_sample_file_is_refused_naming_the_file(tmp_path, text, field, words):
    path = tmp_path / "own.yaml"
    path.write_text(text)
    with pytest.raises(InputError) as caught:
        overlay_config(defaults(), path)
    assert caught.value.path == str(path) and caught.value.field == field
    assert words in caught.value.problem


def test_the_study_keys_are_the_ones_every_sample_shares():
    assert set(STUDY_KEYS) <= set(defaults())
