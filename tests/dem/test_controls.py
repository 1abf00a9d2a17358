"""The loading-control registry is the config schema's list of controls."""

from pathlib import Path

import yaml

import ctdem
from ctdem.dem.controls import CONTROLS, nominal_rate


def test_schema_enum_is_the_registry():
    schema = yaml.safe_load((Path(ctdem.__file__).parent / "config.schema.yaml").read_text())
    enum = schema["properties"]["dem"]["properties"]["control"]["enum"]
    assert sorted(enum) == sorted(CONTROLS)
    assert len({c.kernel_id for c in CONTROLS.values()}) == len(CONTROLS)


def test_nominal_rate_reads_the_controls_key():
    dem = {"velocity_m_s": 0.02, "cmod_rate_m_s": 0.001}
    assert nominal_rate({**dem, "control": "velocity"}) == 0.02
    assert nominal_rate({**dem, "control": "cmod"}) == 0.001
