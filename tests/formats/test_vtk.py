"""The VTK export folder: one table drives writer and reader, meshio reads every file back."""

import json
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from ctdem.errors import InputError
from ctdem.formats import vtk
from ctdem.formats.vtk import ARRAYS, SETS, Frame, Piece, check_target, read_piece, read_vtk


def _values(a, length, rng):
    shape = (length,) if a.components == 1 else (length, a.components)
    return (rng.random(shape) * 100).astype(a.dtype)


def _piece(set_, n_points, n_cells, rng):
    width = 1 if set_ == "particles" else 2
    cells = rng.integers(0, n_points, (n_cells, width)) if n_points else np.zeros((0, width))
    return Piece(rng.random((n_points, 3)), cells,
                 {a.name: _values(a, n_points, rng) for a in ARRAYS
                  if a.set == set_ and a.where == "point"},
                 {a.name: _values(a, n_cells, rng) for a in ARRAYS
                  if a.set == set_ and a.where == "cell"})


def _frames(rng, empty_crack_at=("pre80",)):
    frames = []
    for k, state in enumerate(("pre80", "peak", "post80", "end")):
        sizes = {"particles": (9, 9), "bonds": (8, 12), "crack": (4, 3), "force_chains": (5, 4)}
        if state in empty_crack_at:
            sizes["crack"] = (0, 0)
        frames.append(Frame(state, {"step": 100 * k, "t": 1e-4 * k, "P": 10.0 * k,
                                    "v_top": 1e-6 * k, "cmod": 1e-7 * k}, 2.5 * k,
                            {s: _piece(s, *sizes[s], rng) for s in SETS}))
    return frames


def test_every_array_is_written_and_read_back_by_meshio_with_its_dtype(tmp_path):
    frames = _frames(np.random.default_rng(0))
    folder = vtk.write_vtk(tmp_path / "vtk", frames, parameters={"force_chain_fraction": 0.5})
    export = read_vtk(folder)
    assert [s["state"] for s in export.info["states"]] == ["pre80", "peak", "post80", "end"]
    for frame in frames:
        for set_, piece in frame.pieces.items():
            mesh = read_piece(export, set_, frame.state)
            if len(piece.cells):  # and meshio itself reads the file
                direct = meshio.read(folder / vtk.piece_file(set_, frame.state))
                np.testing.assert_array_equal(direct.points, piece.points)
                np.testing.assert_array_equal(direct.cells[0].data, piece.cells)
            assert mesh.points.shape == piece.points.shape
            for name, value in piece.point_data.items():
                assert mesh.point_data[name].dtype == value.dtype, (set_, name)
                np.testing.assert_array_equal(mesh.point_data[name], value)
            for name, value in piece.cell_data.items():
                assert mesh.cell_data[name][0].dtype == value.dtype, (set_, name)
                np.testing.assert_array_equal(mesh.cell_data[name][0], value)


def test_the_pvd_lists_each_state_at_its_time_in_order(tmp_path):
    frames = _frames(np.random.default_rng(1))
    folder = vtk.write_vtk(tmp_path / "vtk", frames)
    for set_ in SETS:
        root = ET.parse(folder / f"{set_}.pvd").getroot()
        assert root.get("type") == "Collection"
        listed = [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]
        assert listed == [(f.attrs["t"], f"{set_}_{f.state}.vtu") for f in frames]
        assert all((folder / name).is_file() for _, name in listed)
    assert read_vtk(folder).series["crack"][1] == (1e-4, "crack_peak.vtu")


def test_export_json_holds_provenance_states_and_counts(tmp_path):
    source = tmp_path / "sim.h5"
    source.write_bytes(b"stand-in")
    frames = _frames(np.random.default_rng(2))
    folder = vtk.write_vtk(tmp_path / "vtk", frames, inputs=[source],
                           parameters={"force_chain_fraction": 0.4})
    info = json.loads((folder / vtk.INFO_FILE).read_text())
    assert info["parameters"] == {"force_chain_fraction": 0.4}
    assert list(info["inputs"]) == [str(source)] and len(info["inputs"][str(source)]) == 64
    peak = info["states"][1]
    assert peak["state"] == "peak" and peak["step"] == 100 and peak["P_N"] == 10.0
    assert peak["t_s"] == 1e-4 and peak["force_chain_threshold_N"] == 2.5
    assert peak["counts"]["bonds"] == {"points": 8, "cells": 12}
    assert info["states"][0]["counts"]["crack"] == {"points": 0, "cells": 0}


def test_physical_arrays_say_their_unit_in_their_name():
    for a in ARRAYS:
        if a.unit not in ("1", "label"):
            assert a.name.endswith(f"_{a.unit}"), a.name


def test_a_piece_with_an_array_outside_the_table_is_a_bug(tmp_path):
    frames = _frames(np.random.default_rng(3))
    frames[0].pieces["bonds"].cell_data["velocity"] = np.zeros(12)
    with pytest.raises(ValueError, match="velocity"):
        vtk.write_vtk(tmp_path / "vtk", frames)
    assert list(tmp_path.iterdir()) == []


def test_a_failed_write_leaves_nothing_and_keeps_an_earlier_export(tmp_path, monkeypatch):
    folder = vtk.write_vtk(tmp_path / "vtk", _frames(np.random.default_rng(4)))
    before = sorted(p.name for p in folder.iterdir())
    calls, write = [], meshio.write

    def failing(path, mesh, **options):
        calls.append(path)
        if len(calls) == 3:
            raise OSError("disk full")
        return write(path, mesh, **options)

    monkeypatch.setattr(vtk.meshio, "write", failing)
    with pytest.raises(OSError):
        vtk.write_vtk(tmp_path / "vtk", _frames(np.random.default_rng(5)))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["vtk"]
    assert sorted(p.name for p in folder.iterdir()) == before
    calls.clear()
    with pytest.raises(OSError):
        vtk.write_vtk(tmp_path / "new", _frames(np.random.default_rng(5)))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["vtk"]


def test_a_new_export_replaces_an_old_one_whole(tmp_path):
    folder = vtk.write_vtk(tmp_path / "vtk", _frames(np.random.default_rng(6)))
    fewer = _frames(np.random.default_rng(7))[:2]
    vtk.write_vtk(folder, fewer)
    assert not (folder / "particles_end.vtu").exists()
    assert [s["state"] for s in read_vtk(folder).info["states"]] == ["pre80", "peak"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["vtk"]


def test_the_target_may_be_new_empty_or_an_export_but_nothing_else(tmp_path):
    assert check_target(tmp_path / "new") == tmp_path / "new"
    (tmp_path / "empty").mkdir()
    check_target(tmp_path / "empty")
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "sim.h5").write_bytes(b"")
    with pytest.raises(InputError, match="holds 'sim.h5', which is not part of an export"):
        check_target(tmp_path / "results")
    (tmp_path / "file").write_text("")
    with pytest.raises(InputError, match="is a file, not a folder"):
        check_target(tmp_path / "file")


def test_the_docs_list_every_array(doc_section):
    words = doc_section("VTK export").words()
    missing = sorted({a.name for a in ARRAYS} - words)
    assert not missing, missing
    assert set(SETS) <= words and vtk.INFO_FILE in doc_section("VTK export").text
