"""ctdem.formats.phases: phases.h5 written and read from one table, as the doc says."""

import h5py
import numpy as np
import pytest

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX, PHASE_OUTSIDE, PHASE_VOID
from ctdem.errors import InputError
from ctdem.formats.phases import PHASES_ATTRS, PHASES_DATASETS, read_phases, write_phases


def _phase_map():
    rng = np.random.default_rng(0)
    phase = rng.choice([PHASE_VOID, PHASE_MATRIX, PHASE_AGGREGATE, PHASE_OUTSIDE],
                       (40, 30)).astype(np.uint8)
    label = np.where(phase == PHASE_AGGREGATE, rng.integers(1, 9, phase.shape), 0)
    arrays = {"phase": phase, "aggregate_label": label.astype(np.int32),
              "image": rng.random(phase.shape).astype(np.float32)}
    attrs = {"pixel_size_m": 1e-4, "pixel_size_is_assumption": False,
             "pixel_size_origin": "given", "source_image": "slice.tif", "slice": -1,
             "threshold_void_matrix": 0.3, "threshold_matrix_aggregate": 0.66,
             "n_aggregates": 8, "segment_method": "threshold"}
    return arrays, attrs


def test_phases_round_trip_with_units(tmp_path):
    arrays, attrs = _phase_map()
    path = write_phases(tmp_path / "phases.h5", arrays, attrs, parameters={"seed": 1})
    phase, label, pixel_size = read_phases(path)
    np.testing.assert_array_equal(phase, arrays["phase"])
    np.testing.assert_array_equal(label, arrays["aggregate_label"])
    assert phase.dtype == np.uint8 and label.dtype == np.int32
    assert pixel_size == attrs["pixel_size_m"]
    with h5py.File(path, "r") as h5:
        for d in PHASES_DATASETS:
            assert h5[d.name].dtype == np.dtype(d.dtype)
            assert h5[d.name].attrs["units"] == d.unit
            np.testing.assert_array_equal(h5[d.name][()], arrays[d.name])
        for key, value in attrs.items():
            assert h5.attrs[key] == value


def test_phases_writer_takes_exactly_the_table(tmp_path):
    arrays, attrs = _phase_map()
    with pytest.raises(ValueError, match="phases.h5 takes"):
        write_phases(tmp_path / "a.h5", {k: arrays[k] for k in ("phase", "image")}, attrs)
    with pytest.raises(ValueError, match="phases.h5 takes"):
        write_phases(tmp_path / "a.h5", arrays, dict(attrs, extra=1))


def test_phases_reader_checks_units(tmp_path):
    arrays, attrs = _phase_map()
    path = write_phases(tmp_path / "phases.h5", arrays, attrs)
    with h5py.File(path, "a") as h5:
        h5["aggregate_label"].attrs["units"] = "1"
    with pytest.raises(InputError, match="units are '1', expected 'label'"):
        read_phases(path)


def test_phases_table_is_the_doc(doc_section):
    section = doc_section("phases.h5")
    section.check_table(PHASES_DATASETS)
    assert set(PHASES_ATTRS) <= section.words()
