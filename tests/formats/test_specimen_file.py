"""ctdem.formats.specimen: specimen_D{mm}.h5 written and read from one table, as the doc says."""

import h5py
import numpy as np

from ctdem.formats.assembly import assembly_arrays
from ctdem.formats.hdf5 import write_h5
from ctdem.formats.specimen import (
    CUT_REPORT_ATTRS,
    SPECIMEN_ATTRS,
    SPECIMEN_DATASETS,
    Specimen,
    read_specimen,
    write_specimen,
)


def _specimen(asm):
    spec = Specimen(asm, 0.02, [10], [11], "rod", 10.0, [4, 5], [6, 7], "areas",
                    0.012)
    spec.cut_report = {"fragments_dropped": 1, "fragment_spheres_dropped": 3,
                       "loose_spheres_dropped": 2, "contacts_top": 3, "contacts_bottom": 4,
                       "seat": {"top": {"removed": 1, "depth_m": 1e-4, "travel_m": None}}}
    return spec


def test_specimen_round_trip_with_units(tmp_path, small_assembly):
    spec = _specimen(small_assembly)
    path = write_specimen(tmp_path / "specimen_D20.h5", spec)
    back = read_specimen(path)
    for name, array in assembly_arrays(spec.asm).items():
        np.testing.assert_array_equal(assembly_arrays(back.asm)[name], array)
    for key in ("top", "bottom", "cmod_left", "cmod_right"):
        np.testing.assert_array_equal(getattr(back, key), getattr(spec, key))
    for key in ("diameter", "loading_kind", "stiffness_factor", "cmod_kind", "gauge_length"):
        assert getattr(back, key) == getattr(spec, key)
    assert (back.asm.density, back.asm.thickness, back.asm.mass_rule) == (2400.0, 0.05, "union")
    assert back.asm.attrs["bond_tolerance"] == 0.1
    with h5py.File(path, "r") as h5:
        for d in SPECIMEN_DATASETS:
            assert h5[d.name].dtype == np.dtype(d.dtype)
            assert h5[d.name].attrs["units"] == d.unit
        for key in SPECIMEN_ATTRS + CUT_REPORT_ATTRS:
            group, _, name = key.rpartition("/")
            assert name in h5[group or "/"].attrs
        assert np.isnan(h5["loading"].attrs["top_seat_travel_m"])
        assert "bottom_seat_removed" not in h5["loading"].attrs


def test_specimen_reader_takes_a_file_written_by_hand(tmp_path):
    # no clusters, ids with units "1", no density: read as the solver always has
    x = np.array([0.0, 1e-3, 0.0, 0.0])
    ds = {"particles/x": (x, "m"), "particles/y": (np.array([0.0, 0.0, 1e-3, -1e-3]), "m"),
          "particles/r": (np.full(4, 5e-4), "m"), "particles/phase": (np.ones(4, int), "1"),
          "particles/cluster": (np.full(4, -1), "1"), "loading/top": (np.array([2]), "1"),
          "loading/bottom": (np.array([3]), "1"), "cmod/left": (np.array([0]), "1"),
          "cmod/right": (np.array([1]), "1")}
    path = write_h5(tmp_path / "hand.h5", ds, {"diameter_m": 2e-3, "thickness_m": 1e-3})
    spec = read_specimen(path)
    assert spec.asm.cluster_mass.size == 0 and np.isnan(spec.asm.density)
    assert (spec.loading_kind, spec.stiffness_factor) == ("rod", 10.0)
    assert spec.top.tolist() == [2] and spec.asm.phase.dtype == np.uint8


def test_specimen_table_is_the_doc(doc_section):
    section = doc_section("assembly.h5")
    section.check_table(SPECIMEN_DATASETS)
    assert {key.rpartition("/")[2] for key in SPECIMEN_ATTRS + CUT_REPORT_ATTRS} \
        <= section.words()
