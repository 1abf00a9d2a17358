"""ctdem.formats.assembly: assembly.h5 written and read from one table, as the doc says."""

import h5py
import numpy as np

from ctdem.formats.assembly import (
    ASSEMBLY_ATTRS,
    ASSEMBLY_DATASETS,
    assembly_arrays,
    read_assembly,
    write_assembly,
)


def test_assembly_round_trip_with_units(tmp_path, small_assembly):
    asm = small_assembly
    path = write_assembly(tmp_path / "assembly.h5", asm, parameters={"pack": {}})
    back = read_assembly(path)
    for name, array in assembly_arrays(asm).items():
        np.testing.assert_array_equal(assembly_arrays(back)[name], array)
    assert (back.density, back.thickness, back.mass_rule) == (2400.0, 0.05, "union")
    assert back.attrs["mesostructure"] == "ct" and back.attrs["bond_tolerance"] == 0.1
    np.testing.assert_array_equal(back.attrs["field_m"], asm.attrs["field_m"])
    with h5py.File(path, "r") as h5:
        for d in ASSEMBLY_DATASETS:
            assert h5[d.name].dtype == np.dtype(d.dtype)
            assert h5[d.name].attrs["units"] == d.unit
        for key in ASSEMBLY_ATTRS:
            group, _, name = key.rpartition("/")
            assert name in h5[group or "/"].attrs


def test_assembly_table_is_the_doc(doc_section):
    section = doc_section("assembly.h5")
    section.check_table(ASSEMBLY_DATASETS, until="- specimen only")
    assert {key.rpartition("/")[2] for key in ASSEMBLY_ATTRS} <= section.words()
