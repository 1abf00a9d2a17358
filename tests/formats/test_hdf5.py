"""ctdem.formats.hdf5: units, provenance, atomic writes; ctdem.config: schema validation."""

import json

import h5py
import numpy as np
import pytest

from ctdem import __version__
from ctdem.config import defaults, load_config, load_sample, validate_config
from ctdem.errors import InputError
from ctdem.formats.hdf5 import atomic_path, read_attrs, read_datasets, write_h5


def test_write_h5_stores_units_and_provenance(tmp_path):
    source = tmp_path / "in.bin"
    source.write_bytes(b"abc")
    out = write_h5(tmp_path / "a.h5", {"particles/x": (np.arange(3.0), "m")},
                   attrs={"diameter_m": 0.05, "particles/count": 3},
                   inputs=[source], parameters={"seed": 7})
    data = read_datasets(out, ["particles/x"], units={"particles/x": "m"})
    np.testing.assert_array_equal(data["particles/x"], [0.0, 1.0, 2.0])
    attrs = read_attrs(out)
    assert attrs["ctdem_version"] == __version__
    assert attrs["diameter_m"] == 0.05
    # sha256 of b"abc"
    assert json.loads(attrs["inputs"])[str(source)].startswith("ba7816bf")
    assert json.loads(attrs["parameters"]) == {"seed": 7}
    assert read_attrs(out, "particles")["count"] == 3


def test_wrong_units_and_missing_dataset_name_the_field(tmp_path):
    out = write_h5(tmp_path / "a.h5", {"r": (np.ones(2), "mm")})
    with pytest.raises(InputError, match=r"a\.h5: /r: units are 'mm', expected 'm'"):
        read_datasets(out, ["r"], units={"r": "m"})
    with pytest.raises(InputError, match=r"/phase: dataset missing"):
        read_datasets(out, ["phase"])


def test_atomic_write_leaves_nothing_on_failure(tmp_path):
    target = tmp_path / "out.h5"
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            with h5py.File(tmp, "w") as h5:
                h5["x"] = 1
            raise RuntimeError("interrupted")
    assert list(tmp_path.iterdir()) == []


def test_config_defaults_and_unknown_keys(tmp_path):
    config = defaults()
    assert config["results_dir"] == "results"
    with pytest.raises(InputError, match="'bogus' was unexpected"):
        validate_config({"bogus": 1})
    bad = tmp_path / "c.yaml"
    bad.write_text("results_dir: [1, 2]\n")
    with pytest.raises(InputError, match=r"c\.yaml: results_dir"):
        load_config(bad)


def test_sample_description_is_real_and_states_its_assumption():
    sample = load_sample("data/sample/sample.yaml")
    assert sample["pixel_size_mm"] == 0.2
    assert sample["pixel_size_is_assumption"] is True
    with open(sample["image"], "rb") as handle:
        assert handle.read(2) == b"P5"
