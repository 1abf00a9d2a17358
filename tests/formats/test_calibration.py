"""calibration.yaml: written atomically, read back as written, refused when incomplete."""

import pytest
import yaml

from ctdem.config import defaults, validate_config
from ctdem.errors import InputError
from ctdem.formats.calibration import RECORD_FIELDS, read_calibration, write_calibration


def _record():
    record = {key: f"value of {key}" for key in RECORD_FIELDS}
    record["measured"] = {"E_Pa": 3.0e10, "nu": 0.21, "f_c_Pa": float("inf")}
    return record


def test_round_trip_and_the_file_is_a_config(tmp_path):
    material = dict(defaults()["material"], matrix_E_GPa=21.5)
    path = write_calibration(tmp_path / "c.yaml", material, _record())
    got_material, got_record = read_calibration(path)
    assert got_material == material
    assert got_record["measured"] == {"E_Pa": 3.0e10, "nu": 0.21, "f_c_Pa": None}
    assert list(got_record) == list(RECORD_FIELDS)
    config = validate_config(yaml.safe_load(path.read_text()), source=str(path))
    assert config["material"]["matrix_E_GPa"] == 21.5


def test_an_incomplete_record_is_refused_on_write_and_on_read(tmp_path):
    record = _record()
    del record["history"]
    with pytest.raises(ValueError, match="history"):
        write_calibration(tmp_path / "c.yaml", {}, record)
    assert not (tmp_path / "c.yaml").exists()
    (tmp_path / "d.yaml").write_text("material: {}\ncalibration: {source: x}\n")
    with pytest.raises(InputError, match="d.yaml: calibration.created_utc: missing"):
        read_calibration(tmp_path / "d.yaml")
