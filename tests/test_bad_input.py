"""Bad input, every verb: exit code 2, one line naming the file, the field and the fix, no output.

Each case runs ``ctdem <verb>`` as a user would (through :func:`ctdem.cli.main`) on a small
world of real files made once per session by the verbs themselves (a phantom slice, its phase
map, an assembly, a specimen, a synthetic simulation and its metrics), then breaks one thing.
"""

from __future__ import annotations

import json
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import h5py
import numpy as np
import pytest

from ctdem.cli import main
from simfactory import make_sim


@dataclass
class World:
    """The good files every case starts from (read-only: a case copies what it breaks)."""

    root: Path
    image: Path
    phases: Path
    assembly: Path
    specimen: Path
    sim: Path
    metrics: Path


@pytest.fixture(scope="module")
def world(tmp_path_factory) -> World:
    root = tmp_path_factory.mktemp("world")
    image, phases = root / "slice.pgm", root / "phases.h5"
    assembly, specimen = root / "assembly.h5", root / "specimen.h5"
    sim, metrics = root / "sim.h5", root / "metrics.json"
    assert main(["phantom", "-o", str(image), "--truth", str(root / "truth.h5"),
                 "--pixel-size-mm", "0.2", "--size-mm", "30", "30", "--seed", "1"]) == 0
    assert main(["segment", str(image), "--pixel-size-mm", "0.2", "-o", str(phases)]) == 0
    assert main(["pack", str(phases), "-o", str(assembly)]) == 0
    assert main(["cut", str(assembly), "--diameter-mm", "20", "-o", str(specimen)]) == 0
    make_sim(sim, D_mm=20.0)
    assert main(["analyze", str(sim), "-o", str(metrics)]) == 0
    return World(root, image, phases, assembly, specimen, sim, metrics)


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def _config(tmp: Path, text: str) -> Path:
    return _write(tmp / "bad.yaml", text)


def _h5_without(world_file: Path, tmp: Path, dataset: str) -> Path:
    out = tmp / world_file.name
    shutil.copy(world_file, out)
    with h5py.File(out, "a") as h5:
        del h5[dataset]
    return out


def _h5_attr(world_file: Path, tmp: Path, name: str, value) -> Path:
    out = tmp / world_file.name
    shutil.copy(world_file, out)
    with h5py.File(out, "a") as h5:
        if value is None:
            del h5.attrs[name]
        else:
            h5.attrs[name] = value
    return out


def _phases_with(world: World, tmp: Path, edit) -> Path:
    out = tmp / "phases.h5"
    shutil.copy(world.phases, out)
    with h5py.File(out, "a") as h5:
        edit(h5)
    return out


def _set_pixel(h5):
    h5["phase"][0, 0] = 7


def _units(h5):
    h5["phase"].attrs["units"] = "m"


def _csv(tmp: Path, text: str) -> Path:
    return _write(tmp / "packing.csv", text)


GOOD_CSV = "x_m,y_m,r_m\n0,0,0.001\n0.002,0,0.001\n0,0.002,0.001\n0.002,0.002,0.001\n"


@dataclass
class Case:
    """One bad input: the argv it makes, the words its one error line must hold."""

    name: str
    argv: Callable[[World, Path, Path], list]  # (world, tmp, out) -> argv
    match: str
    output: str = "out.h5"  # the output name the case must not leave behind


CASES = [
    # --- config ---------------------------------------------------------------------------
    Case("config unknown key", lambda w, t, o: ["pack", str(w.phases), "-o", str(o), "--config",
         str(_config(t, "pack: {nonsense: 1}\n"))], "allowed keys: bond_tolerance"),
    Case("config out of bounds", lambda w, t, o: ["pack", str(w.phases), "-o", str(o), "--config",
         str(_config(t, "pack: {seed: -3}\n"))], "pack.seed"),
    Case("config NaN", lambda w, t, o: ["simulate", str(w.specimen), "-o", str(o), "--config",
         str(_config(t, "dem: {damping: .nan}\n"))], "dem.damping: nan is not a finite number"),
    Case("config wrong type", lambda w, t, o: ["cut", str(w.assembly), "--diameter-mm", "20",
         "-o", str(o), "--config", str(_config(t, "specimen: {loading: 3}\n"))],
         "specimen.loading"),
    Case("config missing", lambda w, t, o: ["pack", str(w.phases), "-o", str(o), "--config",
         str(t / "none.yaml")], "none.yaml"),
    Case("config not YAML", lambda w, t, o: ["pack", str(w.phases), "-o", str(o), "--config",
         str(_config(t, "pack: [unclosed\n"))], "bad.yaml"),
    # --- phantom --------------------------------------------------------------------------
    Case("phantom truth is the image", lambda w, t, o: ["phantom", "-o", str(t / "p.tif"),
         "--truth", str(t / "p.tif")], "is also the output of -o", output="p.tif"),
    # --- segment --------------------------------------------------------------------------
    Case("segment missing image", lambda w, t, o: ["segment", str(t / "none.pgm"),
         "--pixel-size-mm", "0.2", "-o", str(o)], "file not found"),
    Case("segment truncated PGM", lambda w, t, o: ["segment", str(_write(
         t / "cut.pgm", "P5\n30 30\n255\n" + "x" * 10)), "--pixel-size-mm", "0.2", "-o", str(o)],
         "cut.pgm"),
    Case("segment not an image", lambda w, t, o: ["segment", str(_write(t / "x.png", "hello")),
         "--pixel-size-mm", "0.2", "-o", str(o)], "x.png"),
    Case("segment no pixel size", lambda w, t, o: ["segment", str(w.image), "-o", str(o)],
         "pixel_size_mm"),
    Case("segment negative pixel size", lambda w, t, o: ["segment", str(w.image),
         "--pixel-size-mm", "-1", "-o", str(o)], "pixel"),
    Case("segment slice of a 2-D image", lambda w, t, o: ["segment", str(w.image),
         "--pixel-size-mm", "0.2", "--slice", "4", "-o", str(o)], "slice"),
    Case("segment output is the input", lambda w, t, o: ["segment", str(w.image),
         "--pixel-size-mm", "0.2", "-o", str(w.image)], "is the input", output=""),
    Case("segment output is a folder", lambda w, t, o: ["segment", str(w.image),
         "--pixel-size-mm", "0.2", "-o", str(t)], "is an existing folder", output=""),
    # --- pack -----------------------------------------------------------------------------
    Case("pack missing phases", lambda w, t, o: ["pack", str(t / "none.h5"), "-o", str(o)],
         "file not found"),
    Case("pack not HDF5", lambda w, t, o: ["pack", str(_write(t / "p.h5", "text")), "-o", str(o)],
         "p.h5"),
    Case("pack no phase dataset", lambda w, t, o: ["pack", str(_h5_without(w.phases, t, "phase")),
         "-o", str(o)], "phase"),
    Case("pack no pixel size", lambda w, t, o: ["pack", str(_h5_attr(w.phases, t, "pixel_size_m",
         None)), "-o", str(o)], "pixel_size_m"),
    Case("pack negative pixel size", lambda w, t, o: ["pack", str(_h5_attr(w.phases, t,
         "pixel_size_m", -1e-4)), "-o", str(o)], "pixel_size_m"),
    Case("pack bad phase code", lambda w, t, o: ["pack", str(_phases_with(w, t, _set_pixel)),
         "-o", str(o)], "codes outside"),
    Case("pack wrong units", lambda w, t, o: ["pack", str(_phases_with(w, t, _units)),
         "-o", str(o)], "units"),
    Case("pack too large to fit in memory", lambda w, t, o: ["pack", str(_h5_attr(
         w.phases, t, "pixel_size_m", 1.0)), "-o", str(o)], "memory"),
    Case("pack random negative diameter", lambda w, t, o: ["pack", "--random", "--diameter-mm",
         "-5", "-o", str(o)], "--diameter-mm"),
    Case("pack output is the input", lambda w, t, o: ["pack", str(w.phases), "-o",
         str(w.phases)], "is the input", output=""),
    Case("pack report is the output", lambda w, t, o: ["pack", str(w.phases), "-o", str(o),
         "--report", str(o)], "is also the output"),
    # --- cut ------------------------------------------------------------------------------
    Case("cut missing assembly", lambda w, t, o: ["cut", str(t / "none.h5"), "--diameter-mm",
         "20", "-o", str(o)], "file not found"),
    Case("cut negative diameter", lambda w, t, o: ["cut", str(w.assembly), "--diameter-mm",
         "-20", "-o", str(o)], "--diameter-mm"),
    Case("cut phases file given", lambda w, t, o: ["cut", str(w.phases), "--diameter-mm", "20",
         "-o", str(o)], "phases.h5"),
    Case("cut no particle radii", lambda w, t, o: ["cut", str(_h5_without(w.assembly, t,
         "particles/r")), "--diameter-mm", "20", "-o", str(o)], "particles/r"),
    Case("cut output is the input", lambda w, t, o: ["cut", str(w.assembly), "--diameter-mm",
         "20", "-o", str(w.assembly)], "is the input", output=""),
    Case("cut output in a file's place", lambda w, t, o: ["cut", str(w.assembly),
         "--diameter-mm", "20", "-o", str(w.image / "x.h5")], "is a file, not a folder",
         output=""),
    # --- import ---------------------------------------------------------------------------
    Case("import missing CSV", lambda w, t, o: ["import", str(t / "none.csv"), "-o", str(o)],
         "file not found"),
    Case("import missing column", lambda w, t, o: ["import", str(_csv(t, "x_m,y_m\n0,0\n")),
         "-o", str(o)], "r_m: column missing"),
    Case("import not numbers", lambda w, t, o: ["import", str(_csv(t, "x_m,y_m,r_m\n0,a,1e-3\n")),
         "-o", str(o)], "y_m"),
    Case("import negative radius", lambda w, t, o: ["import", str(_csv(
         t, "x_m,y_m,r_m\n0,0,-1e-3\n")), "-o", str(o)], "r_m: non-positive radius"),
    Case("import unknown phase", lambda w, t, o: ["import", str(_csv(
         t, "x_m,y_m,r_m,phase\n0,0,1e-3,rock\n")), "-o", str(o)], "phase: unknown value"),
    Case("import empty", lambda w, t, o: ["import", str(_csv(t, "x_m,y_m,r_m\n")), "-o", str(o)],
         "no rows"),
    Case("import coincident centres", lambda w, t, o: ["import", str(_csv(
         t, GOOD_CSV + "0,0,0.001\n")), "-o", str(o)], "same centre"),
    Case("import a 10 m sphere", lambda w, t, o: ["import", str(_csv(
         t, GOOD_CSV + "0,0.5,10\n")), "-o", str(o)], "a sphere of r = 1e+04 mm"),
    Case("import millimetres for metres", lambda w, t, o: ["import", str(_csv(
         t, GOOD_CSV.replace("0.002", "2").replace("0.001", "1"))), "-o", str(o)],
         "coordinates in millimetres, not metres"),
    Case("import stray sphere", lambda w, t, o: ["import", str(_csv(
         t, GOOD_CSV + "1.0,1.0,0.001\n")), "-o", str(o)], "not connected"),
    Case("import unknown loading body", lambda w, t, o: ["import", str(_csv(t, GOOD_CSV)), "-o",
         str(o), "--loading", "anvil"], "specimen.loading: unknown loading body 'anvil'"),
    Case("import output is the input", lambda w, t, o: ["import", str(_csv(t, GOOD_CSV)), "-o",
         str(t / "packing.csv")], "is the input", output=""),
    # --- simulate -------------------------------------------------------------------------
    Case("simulate missing specimen", lambda w, t, o: ["simulate", str(t / "none.h5"), "-o",
         str(o)], "file not found"),
    Case("simulate an assembly, not a specimen", lambda w, t, o: ["simulate", str(w.assembly),
         "-o", str(o)], "assembly.h5"),
    Case("simulate unknown preset", lambda w, t, o: ["simulate", str(w.specimen), "-o", str(o),
         "--preset", "turbo"], "turbo"),
    Case("simulate dt above critical", lambda w, t, o: ["simulate", str(w.specimen), "-o",
         str(o), "--config", str(_config(t, "dem: {dt_s: 1.0e-3}\n"))], "critical"),
    Case("simulate output is the input", lambda w, t, o: ["simulate", str(w.specimen), "-o",
         str(w.specimen)], "is the input", output=""),
    Case("simulate output is a folder", lambda w, t, o: ["simulate", str(w.specimen), "-o",
         str(t)], "is an existing folder", output=""),
    # --- analyze --------------------------------------------------------------------------
    Case("analyze missing sim", lambda w, t, o: ["analyze", str(t / "none.h5"), "-o", str(o)],
         "file not found", output="out.json"),
    Case("analyze no series", lambda w, t, o: ["analyze", str(_h5_without(w.sim, t, "series")),
         "-o", str(o)], "series", output="out.json"),
    Case("analyze a specimen, not a sim", lambda w, t, o: ["analyze", str(w.specimen), "-o",
         str(o)], "specimen.h5", output="out.json"),
    Case("analyze output is the input", lambda w, t, o: ["analyze", str(w.sim), "-o",
         str(w.sim)], "is the input", output=""),
    Case("analyze output is a folder", lambda w, t, o: ["analyze", str(w.sim), "-o", str(t)],
         "is an existing folder", output=""),
    # --- export ---------------------------------------------------------------------------
    Case("export missing sim", lambda w, t, o: ["export", str(t / "none.h5"), "-o", str(o)],
         "none.h5: file not found", output="out"),
    Case("export a text file", lambda w, t, o: ["export", str(_write(t / "notes.h5", "P 12 N\n")),
         "-o", str(o)], "notes.h5: not an HDF5 file; give a sim.h5", output="out"),
    Case("export an assembly, not a sim", lambda w, t, o: ["export", str(w.assembly), "-o",
         str(o)], "assembly.h5: diameter_m: root attribute missing", output="out"),
    Case("export a specimen, not a sim", lambda w, t, o: ["export", str(w.specimen), "-o",
         str(o)], "specimen.h5: /series/step: dataset missing", output="out"),
    Case("export a sim without snapshots", lambda w, t, o: ["export", str(_h5_without(
         w.sim, t, "snapshots")), "-o", str(o)], "/snapshots: no snapshots", output="out"),
    Case("export a snapshot without positions", lambda w, t, o: ["export", str(_h5_without(
         w.sim, t, "snapshots/end/x")), "-o", str(o)], "/snapshots/end/x: dataset missing",
         output="out"),
    Case("export force-chain fraction above 1", lambda w, t, o: ["export", str(w.sim), "-o",
         str(o), "--force-chain-fraction", "50"], "--force-chain-fraction: must be in (0, 1)",
         output="out"),
    Case("export into a folder of other files", lambda w, t, o: ["export", str(w.sim), "-o",
         str(w.root)], "which is not part of an export", output=""),
    Case("export output is the sim", lambda w, t, o: ["export", str(w.sim), "-o", str(w.sim)],
         "is a file, not a folder", output=""),
    # --- report ---------------------------------------------------------------------------
    Case("report missing metrics", lambda w, t, o: ["report", str(t / "none.json"), "-o",
         str(o)], "file not found", output="out"),
    Case("report metrics not JSON", lambda w, t, o: ["report", str(_write(t / "m.json", "{")),
         "-o", str(o)], "m.json", output="out"),
    Case("report metrics a JSON list", lambda w, t, o: ["report", str(_write(
         t / "m.json", "[1, 2]")), "-o", str(o)], "m.json", output="out"),
    Case("report metrics without sigma", lambda w, t, o: ["report", str(_write(
         t / "m.json", json.dumps({k: v for k, v in json.loads(w.metrics.read_text()).items()
                                   if k != "sigma_max_MPa"}))), "-o", str(o)],
         "sigma_max_MPa", output="out"),
    Case("report output is a file", lambda w, t, o: ["report", str(w.metrics), "-o",
         str(w.image)], "slice.pgm", output=""),
]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_bad_input_exits_2_with_one_line_and_no_output(case, world, tmp_path, capsys):
    before = {p: p.stat().st_mtime_ns for p in world.root.iterdir()}
    out = tmp_path / (case.output or "unused")
    code = main([str(a) for a in case.argv(world, tmp_path, out)])
    err = capsys.readouterr().err.strip().splitlines()
    errors = [line for line in err if ": error: " in line]
    assert code == 2, err
    assert len(errors) == 1 and errors[0].startswith("ctdem "), err
    assert case.match in errors[0], errors[0]
    if case.output:
        assert not out.exists()
    leftovers = [p.name for p in tmp_path.rglob("*") if p.name.startswith(".") or
                 p.name.endswith((".tmp.h5", ".ckpt.h5"))]
    assert leftovers == []
    assert {p: p.stat().st_mtime_ns for p in world.root.iterdir()} == before  # inputs intact


def test_the_world_is_good(world):
    with h5py.File(world.specimen) as h5:
        assert h5["particles/r"].shape[0] > 50
    assert np.isfinite(json.loads(world.metrics.read_text())["sigma_max_MPa"])


@pytest.mark.parametrize("verb", ["pack", "cut", "import"])
def test_pack_cut_and_import_refuse_what_does_not_fit_in_memory(verb, world, tmp_path, capsys,
                                                                monkeypatch):
    import ctdem.memory

    monkeypatch.setattr(ctdem.memory, "available_bytes", lambda: 1024)
    out = tmp_path / "out.h5"
    argv = {"pack": ["pack", str(world.phases), "-o", str(out)],
            "cut": ["cut", str(world.assembly), "--diameter-mm", "20", "-o", str(out)],
            "import": ["import", str(_csv(tmp_path, GOOD_CSV)), "-o", str(out)]}[verb]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "GiB of memory" in err and "available" in err
    assert not out.exists()


def test_implausible_imports_pass_with_the_override_and_a_warning(tmp_path, caplog):
    stray = _csv(tmp_path, GOOD_CSV + "1.0,1.0,0.001\n")
    with caplog.at_level("WARNING"):
        assert main(["import", str(stray), "-o", str(tmp_path / "s.h5"),
                     "--allow-implausible"]) == 0
    assert any("--allow-implausible" in r.getMessage() for r in caplog.records)
    with h5py.File(tmp_path / "s.h5") as h5:
        assert h5.attrs["diameter_m"] > 1.0


def test_coincident_centres_are_refused_even_with_the_override(tmp_path, capsys):
    twin = _csv(tmp_path, GOOD_CSV + "0,0,0.0005\n")
    assert main(["import", str(twin), "-o", str(tmp_path / "s.h5"),
                 "--allow-implausible"]) == 2
    assert "data rows 1 and 5 have the same centre" in capsys.readouterr().err
