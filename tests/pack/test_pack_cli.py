"""`ctdem pack`, `ctdem cut`, `ctdem import` on good and bad input: exit codes, messages, files."""

import logging

import numpy as np
import pytest

from ctdem.cli import main
from pack_helpers import ellipse_map, write_phases


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    root = tmp_path_factory.mktemp("packcli")
    phase, label, p = ellipse_map(rows=100, cols=90, n_grains=4, n_voids=1, seed=7)
    phases = write_phases(root / "phases.h5", phase, label, p)
    assembly = root / "assembly.h5"
    assert main(["pack", str(phases), "-o", str(assembly), "--report",
                 str(root / "report.json"), "--figures", str(root / "fig")]) == 0
    return root, phases, assembly


def run(argv, capsys):
    code = main([str(a) for a in argv])
    return code, capsys.readouterr().err


def test_pack_and_cut_write_their_files(files, capsys):
    root, _, assembly = files
    assert assembly.is_file() and (root / "fig" / "assembly.png").is_file()
    assert (root / "fig" / "grading.png").is_file() and (root / "report.json").is_file()
    out = root / "specimen_D15.h5"
    code, _ = run(["cut", assembly, "--diameter-mm", 15, "--center-mm", 9, 10, "-o", out], capsys)
    assert code == 0 and out.is_file()


@pytest.mark.parametrize("broken, field", [
    ({"drop": "aggregate_label"}, "/aggregate_label: dataset missing"),
    ({"units": "m"}, "/phase: units are 'm'"),
])
def test_phases_without_datasets_or_units(tmp_path, capsys, broken, field):
    phase, label, p = ellipse_map(rows=40, cols=40, n_grains=1, n_voids=0)
    bad = write_phases(tmp_path / "bad.h5", phase, label, p, **broken)
    out = tmp_path / "a.h5"
    code, err = run(["pack", bad, "-o", out], capsys)
    assert code == 2 and field in err and "bad.h5" in err
    assert not out.exists()


def test_phases_without_pixel_size(tmp_path, capsys):
    from ctdem.formats import hdf5
    phase, label, _ = ellipse_map(rows=40, cols=40, n_grains=1, n_voids=0)
    bad = hdf5.write_h5(tmp_path / "np.h5", {"phase": (phase, "label"),
                                           "aggregate_label": (label, "label")})
    code, err = run(["pack", bad, "-o", tmp_path / "a.h5"], capsys)
    assert code == 2 and "pixel_size_m" in err
    assert not (tmp_path / "a.h5").exists()


def test_diameter_larger_than_the_field_is_an_error(files, tmp_path, capsys):
    _, _, assembly = files
    out = tmp_path / "s.h5"
    code, err = run(["cut", assembly, "--diameter-mm", 30, "-o", out], capsys)
    assert code == 2 and "--diameter-mm" in err and "does not fit" in err
    assert "at most 18 mm" in err
    assert not out.exists()


def test_diameter_below_three_dmax_is_a_warning(files, tmp_path, capsys, caplog):
    _, _, assembly = files
    out = tmp_path / "s.h5"
    with caplog.at_level(logging.WARNING, logger="ctdem.specimen"):
        code, _ = run(["cut", assembly, "--diameter-mm", 8, "-o", out], capsys)
    assert code == 0 and out.is_file()
    assert any("below 3 d_max" in r.message for r in caplog.records)


def test_grading_not_summing_to_100(files, tmp_path, capsys):
    _, phases, _ = files
    cfg = tmp_path / "c.yaml"
    cfg.write_text("pack:\n  matrix_grading:\n"
                   "    - {d_min_mm: 0.35, d_max_mm: 1.0, percent: 40}\n"
                   "    - {d_min_mm: 1.0, d_max_mm: 2.0, percent: 40}\n")
    out = tmp_path / "a.h5"
    code, err = run(["pack", phases, "--config", cfg, "-o", out], capsys)
    assert code == 2 and "pack.matrix_grading" in err and "sum to 80" in err
    assert not out.exists()
    code, err = run(["pack", "--random", "--diameter-mm", 10, "--config", cfg, "-o", out],
                    capsys)
    assert code == 0  # the random grading is a different key
    cfg.write_text("pack:\n  random:\n    grading:\n"
                   "      - {d_min_mm: 0.5, d_max_mm: 2.0, percent: 101}\n")
    out2 = tmp_path / "b.h5"
    code, err = run(["pack", "--random", "--diameter-mm", 10, "--config", cfg, "-o", out2],
                    capsys)
    assert code == 2 and "pack.random.grading" in err and not out2.exists()


@pytest.mark.parametrize("text, field", [
    ("x_m,y_m\n0,0\n", "r_m: column missing"),
    ("x_m,r_m\n0,1e-3\n", "y_m: column missing"),
    ("x_m,y_m,r_m\n0,0,1e-3\n1e-3,0,0\n", "r_m: non-positive radius in data row 2"),
    ("x_m,y_m,r_m\n0,0,1e-3\n1e-3,-2e-3,-1e-3\n", "r_m: non-positive radius"),
    ("x_m,y_m,r_m\n0,nan,1e-3\n", "y_m: 1 values not finite"),
    ("x_m,y_m,r_m\ninf,0,1e-3\n", "x_m: 1 values not finite"),
    ("x_m,y_m,r_m,phase\n0,0,1e-3,rock\n", "phase: unknown value 'rock'"),
])
def test_bad_csv(tmp_path, capsys, text, field):
    csv = tmp_path / "p.csv"
    csv.write_text(text)
    out = tmp_path / "s.h5"
    code, err = run(["import", csv, "-o", out], capsys)
    assert code == 2 and field in err and "p.csv" in err
    assert not out.exists()


def test_random_pack_cli(tmp_path, capsys):
    out = tmp_path / "r.h5"
    code, _ = run(["pack", "--random", "--diameter-mm", 20, "--seed", 3, "-o", out], capsys)
    assert code == 0
    from ctdem.formats.assembly import read_assembly
    asm = read_assembly(out)
    assert np.all(np.hypot(asm.x, asm.y) + asm.r <= 10e-3 + 1e-12)
    assert set(np.unique(asm.phase)) <= {1, 2}
    assert np.all(asm.phase[2 * asm.r >= 2e-3] == 2) and np.all(asm.phase[2 * asm.r < 2e-3] == 1)
    code, err = run(["pack", "--random", "-o", out], capsys)
    assert code == 2 and "--diameter-mm" in err


def test_random_rectangle(tmp_path, capsys):
    cfg = tmp_path / "c.yaml"
    cfg.write_text("pack:\n  random:\n    shape: rectangle\n    height_mm: 8\n    grading:\n"
                   "      - {d_min_mm: 0.3, d_max_mm: 1.0, percent: 50}\n"
                   "      - {d_min_mm: 1.0, d_max_mm: 3.0, percent: 50}\n")
    out = tmp_path / "r.h5"
    code, _ = run(["pack", "--random", "--diameter-mm", 16, "--config", cfg, "-o", out], capsys)
    assert code == 0
    from ctdem.formats.assembly import read_assembly
    asm = read_assembly(out)
    assert np.all(np.abs(asm.x) + asm.r <= 8e-3 + 1e-12)
    assert np.all(np.abs(asm.y) + asm.r <= 4e-3 + 1e-12)
    filled = np.sum(np.pi * asm.r**2) / (16e-3 * 8e-3)
    assert filled > 0.7  # a small box: the walls cost density
    # a disc of 8 mm fits the 16 x 8 mm field, one of 10 mm does not
    spec = tmp_path / "s.h5"
    assert run(["cut", out, "--diameter-mm", 8, "-o", spec], capsys)[0] == 0
    code, err = run(["cut", out, "--diameter-mm", 10, "-o", tmp_path / "t.h5"], capsys)
    assert code == 2 and "does not fit the 16 x 8 mm field" in err
