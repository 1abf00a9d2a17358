"""Rule calibrate: a named target outside the default one, with the assembly as its input."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _dry_run(results, *args) -> str:
    done = subprocess.run([sys.executable, "-m", "snakemake", *args, "-n", "--directory",
                           str(ROOT), "--config", f"results_dir={results}"],
                          capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return done.stdout


def test_calibrate_is_a_named_target_fed_by_the_assembly_and_not_in_the_default(tmp_path):
    named = _dry_run(tmp_path, "calibrate")
    assert "rule calibrate_sample:" in named and "rule calibrate:" in named
    assert f"input: {tmp_path}/mortar/assembly.h5" in named
    assert f"output: {tmp_path}/mortar/calibrate/calibration.yaml" in named
    assert "rule simulate:" not in named
    assert "rule calibrate" not in _dry_run(tmp_path)


def test_a_lattice_calibration_needs_no_input(tmp_path):
    config = tmp_path / "lattice.yaml"
    config.write_text("calibrate:\n  source: lattice\n  targets: {E_GPa: 20}\n")
    named = _dry_run(tmp_path, "calibrate", "--configfile", str(config))
    assert "rule calibrate_sample:" in named and "rule pack:" not in named
