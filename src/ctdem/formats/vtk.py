"""VTK files for ParaView (docs/file-formats.md, ``ctdem export``): ``.vtu`` and ``.pvd`` files.

A simulation's snapshots become four sets, each one ``<set>_<state>.vtu`` per state and one
``<set>.pvd`` time series over the states (``timestep`` = the state's time in s): ``particles``
(a vertex per sphere), ``bonds`` (a line per bond), ``crack`` (a line per broken bond) and
``force_chains`` (a line per strong compressive contact); ``export.json`` beside them holds the
provenance, the parameters, and per state its step, time, load, CMOD, the force-chain threshold
and how many points and cells each set has.

One table (:data:`ARRAYS`: set, point or cell, name, dtype, components, unit) drives the writer
(:func:`write_vtk`) and the reader (:func:`read_piece`).  The ``.vtu`` files are VTK XML
unstructured grids written by meshio (binary, zlib), which ParaView, VTK and meshio read.  VTK
arrays have no unit attribute, so every physical array carries its SI unit in its name
(``radius_m``, ``normal_force_N``); points are in metres, z = 0.  The folder is written under a
temporary name beside its target and renamed into place when complete: a failed export leaves
nothing, and a new export replaces an old one whole.
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import os
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Iterator, NamedTuple

import meshio
import numpy as np

from ctdem.errors import InputError
from ctdem.formats.hdf5 import provenance

__all__ = ["Array", "ARRAYS", "SETS", "Piece", "Frame", "VtkExport", "INFO_FILE", "write_vtk",
           "read_vtk", "read_piece", "check_target", "piece_file"]

#: The sets of an export, in the order they are written.
SETS = ("particles", "bonds", "crack", "force_chains")
#: The cell type of each set (a meshio name: a vertex per particle, a line per pair).
_CELL_TYPE = {"particles": "vertex", "bonds": "line", "crack": "line", "force_chains": "line"}
INFO_FILE = "export.json"


class Array(NamedTuple):
    """One data array of a set: where it lives, its name, dtype, components and unit."""

    set: str
    where: str  # "point" or "cell"
    name: str
    dtype: str
    components: int
    unit: str
    required: bool = True


def _pid(set_):
    return Array(set_, "point", "particle_id", "int64", 1, "1")


#: Every array of an export.  Optional ones are written when the snapshot holds their sources
#: (rotation from ``theta``, displacement from ``ux, uy``, forces from ``fn, fs_x, fs_y``).
ARRAYS = (
    Array("particles", "point", "radius_m", "float64", 1, "m"),
    Array("particles", "point", "phase", "uint8", 1, "label"),
    Array("particles", "point", "cluster", "int32", 1, "label"),
    Array("particles", "point", "displacement_m", "float64", 3, "m", False),
    Array("particles", "point", "rotation_rad", "float64", 1, "rad", False),
    _pid("bonds"),
    Array("bonds", "cell", "state", "uint8", 1, "label"),
    Array("bonds", "cell", "kind", "uint8", 1, "label"),
    Array("bonds", "cell", "break_step", "int64", 1, "1"),
    Array("bonds", "cell", "normal_force_N", "float64", 1, "N", False),
    Array("bonds", "cell", "shear_force_N", "float64", 3, "N", False),
    _pid("crack"),
    Array("crack", "cell", "mode", "uint8", 1, "label"),
    Array("crack", "cell", "kind", "uint8", 1, "label"),
    Array("crack", "cell", "break_step", "int64", 1, "1"),
    _pid("force_chains"),
    Array("force_chains", "cell", "normal_force_N", "float64", 1, "N"),
    Array("force_chains", "cell", "shear_force_N", "float64", 3, "N", False),
    Array("force_chains", "cell", "bonded", "uint8", 1, "label", False),
)


class Piece(NamedTuple):
    """One set at one state: points, cells and the arrays on them.

    Attributes
    ----------
    points : (P, 3) ndarray
        Positions (m).
    cells : (C, 1) or (C, 2) ndarray of int
        Vertices (particles) or lines (the other sets), indices into ``points``.
    point_data, cell_data : dict of str to ndarray
        Arrays of :data:`ARRAYS` by name, ``(P[, 3])`` and ``(C[, 3])``.
    """

    points: np.ndarray
    cells: np.ndarray
    point_data: dict
    cell_data: dict


@dataclasses.dataclass
class Frame:
    """One state of an export: its name, ``{step, t, P, v_top, cmod}`` (SI), the
    force-chain threshold (N) and its pieces by set."""

    state: str
    attrs: dict
    force_chain_threshold_N: float
    pieces: dict


@dataclasses.dataclass
class VtkExport:
    """What :func:`read_vtk` finds in an export folder.

    Attributes
    ----------
    folder : pathlib.Path
    info : dict
        ``export.json``: provenance, ``parameters``, ``states`` (one dict per state).
    series : dict of str to list of (float, str)
        Each set's ``.pvd``: ``(timestep in s, file name)`` in order.
    """

    folder: Path
    info: dict
    series: dict


def piece_file(set_: str, state: str) -> str:
    """The file name of one set at one state (``bonds_peak.vtu``)."""
    return f"{set_}_{state}.vtu"


def _arrays(set_, where):
    return [a for a in ARRAYS if a.set == set_ and a.where == where]


def _checked(piece: Piece, set_: str) -> meshio.Mesh:
    """The piece as a meshio mesh, its arrays in the table's order and dtypes."""
    data = {}
    for where, given, length in (("point", piece.point_data, len(piece.points)),
                                 ("cell", piece.cell_data, len(piece.cells))):
        table = _arrays(set_, where)
        unknown = set(given) - {a.name for a in table}
        if unknown:
            raise ValueError(f"{set_}: arrays {sorted(unknown)} are not in ARRAYS")
        data[where] = {}
        for a in table:
            if a.name not in given:
                if a.required:
                    raise ValueError(f"{set_}: required array {a.name} missing")
                continue
            value = np.ascontiguousarray(given[a.name], dtype=a.dtype)
            if value.shape != ((length,) if a.components == 1 else (length, a.components)):
                raise ValueError(f"{set_}/{a.name}: shape {value.shape}, {length} expected")
            data[where][a.name] = value
    cells = np.asarray(piece.cells, dtype=np.int64)
    return meshio.Mesh(np.asarray(piece.points, dtype=np.float64),
                       [(_CELL_TYPE[set_], cells)], point_data=data["point"],
                       cell_data={k: [v] for k, v in data["cell"].items()})


def _write_pvd(path: Path, entries) -> None:
    root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    collection = ET.SubElement(root, "Collection")
    for timestep, name in entries:
        ET.SubElement(collection, "DataSet", timestep=repr(float(timestep)), part="0", file=name)
    ET.indent(root)
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)


def _read_pvd(path: Path) -> list:
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise InputError(path, None, f"not XML ({exc})", "export again with `ctdem export`") \
            from None
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def _json_number(value):
    value = float(value)
    return value if math.isfinite(value) else None


@contextlib.contextmanager
def _atomic_folder(folder: Path) -> Iterator[Path]:
    """Yield an empty temporary folder beside ``folder``; on success it replaces ``folder``."""
    folder = folder.absolute()  # "." has no name to put beside
    folder.parent.mkdir(parents=True, exist_ok=True)
    tmp = folder.with_name(f".{folder.name}.{os.getpid()}.tmp")
    old = folder.with_name(f".{folder.name}.{os.getpid()}.old")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir()
    try:
        yield tmp
        if folder.exists():
            os.replace(folder, old)
        os.replace(tmp, folder)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
        shutil.rmtree(old, ignore_errors=True)


def _is_export_file(name: str) -> bool:
    stem, dot, suffix = name.rpartition(".")
    if name == INFO_FILE or (suffix == "pvd" and stem in SETS):
        return True
    return suffix == "vtu" and any(stem.startswith(f"{s}_") for s in SETS)


def check_target(folder, option: str = "-o") -> Path:
    """Refuse an output folder that holds anything but an earlier export.

    Parameters
    ----------
    folder : path-like
        The folder :func:`write_vtk` will write: it may be missing, empty, or an earlier
        export, which the new one replaces whole.
    option : str
        The option that named it, for the message.

    Returns
    -------
    pathlib.Path

    Raises
    ------
    InputError
        If ``folder`` is a file, or holds a file that an export does not write.
    """
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise InputError(folder, option, "is a file, not a folder", "give a folder")
    if folder.is_dir():
        foreign = sorted(p.name for p in folder.iterdir() if not _is_export_file(p.name))
        if foreign:
            raise InputError(folder, option, f"holds {foreign[0]!r}, which is not part of an "
                             "export", "give a new or empty folder (ctdem export replaces "
                             "only an earlier export)")
    return folder


def write_vtk(folder, frames, *, inputs=(), parameters=None) -> Path:
    """Write an export folder atomically: every set of every frame, one ``.pvd`` per set.

    Parameters
    ----------
    folder : path-like
        The output folder (checked by :func:`check_target` first); replaced whole.
    frames : sequence of Frame
        The states in time order; every frame holds the same sets.
    inputs : sequence of path-like
        Input files of the provenance (hashed).
    parameters : mapping, optional
        The parameters of the export (``force_chain_fraction``).

    Returns
    -------
    pathlib.Path
        ``folder``.
    """
    folder = check_target(folder)
    info = provenance(inputs, parameters)
    info = {**info, "inputs": json.loads(info["inputs"]),
            "parameters": json.loads(info["parameters"]), "states": []}
    sets = [s for s in SETS if frames and s in frames[0].pieces]
    with _atomic_folder(folder) as tmp:
        for frame in frames:
            counts = {}
            for set_ in sets:
                piece = frame.pieces[set_]
                mesh = _checked(piece, set_)
                # meshio cannot compress an empty array; an empty piece is written plain
                meshio.write(tmp / piece_file(set_, frame.state), mesh, file_format="vtu",
                             compression="zlib" if len(piece.cells) else None)
                counts[set_] = {"points": len(piece.points), "cells": len(piece.cells)}
            info["states"].append({
                "state": frame.state, "step": int(frame.attrs["step"]),
                **{f"{k}_{u}": _json_number(frame.attrs.get(k, math.nan)) for k, u in
                   (("t", "s"), ("P", "N"), ("v_top", "m"), ("cmod", "m"))},
                "force_chain_threshold_N": _json_number(frame.force_chain_threshold_N),
                "counts": counts})
        for set_ in sets:
            _write_pvd(tmp / f"{set_}.pvd", [(f.attrs["t"], piece_file(set_, f.state))
                                             for f in frames])
        (tmp / INFO_FILE).write_text(json.dumps(info, indent=1) + "\n")
    return folder


def read_vtk(folder) -> VtkExport:
    """Read an export folder's ``export.json`` and ``.pvd`` series.

    Raises
    ------
    InputError
        If the folder has no ``export.json`` or a ``.pvd`` it lists is missing.
    """
    folder = Path(folder)
    info_path = folder / INFO_FILE
    if not info_path.is_file():
        raise InputError(info_path, None, "file not found", "give a folder `ctdem export` wrote")
    info = json.loads(info_path.read_text())
    series = {}
    for set_ in info["states"][0]["counts"] if info["states"] else ():
        pvd = folder / f"{set_}.pvd"
        if not pvd.is_file():
            raise InputError(pvd, None, "file not found", "export again with `ctdem export`")
        series[set_] = _read_pvd(pvd)
    return VtkExport(folder, info, series)


def _empty_piece(path: Path, set_: str) -> meshio.Mesh:
    root = ET.parse(path).getroot()
    names = {where: {d.get("Name") for block in root.iter(tag) for d in block.iter("DataArray")}
             for where, tag in (("point", "PointData"), ("cell", "CellData"))}

    def empty(a):
        return np.zeros((0,) if a.components == 1 else (0, a.components), a.dtype)

    width = 1 if _CELL_TYPE[set_] == "vertex" else 2
    return meshio.Mesh(np.zeros((0, 3)), [(_CELL_TYPE[set_], np.zeros((0, width), np.int64))],
                       point_data={a.name: empty(a) for a in _arrays(set_, "point")
                                   if a.name in names["point"]},
                       cell_data={a.name: [empty(a)] for a in _arrays(set_, "cell")
                                  if a.name in names["cell"]})


def read_piece(export: VtkExport, set_: str, state: str) -> meshio.Mesh:
    """One set at one state, with the table's required arrays checked.

    An empty piece (no cells) is built from the table and the array names in its file:
    meshio reads no empty arrays.

    Raises
    ------
    InputError
        If the state or the set is not in the export, or a required array is missing.
    """
    states = {s["state"]: s for s in export.info["states"]}
    if state not in states or set_ not in states[state]["counts"]:
        raise InputError(export.folder, f"{set_}/{state}", "not in this export",
                         f"choose one of {sorted(states)} and {list(export.series)}")
    path = export.folder / piece_file(set_, state)
    if states[state]["counts"][set_]["cells"] == 0:
        mesh = _empty_piece(path, set_)
    else:
        mesh = meshio.read(path, file_format="vtu")
    for where, data in (("point", mesh.point_data), ("cell", mesh.cell_data)):
        for a in _arrays(set_, where):
            if a.required and a.name not in data:
                raise InputError(path, a.name, f"{where} array missing",
                                 "export again with `ctdem export`")
    return mesh
