"""The real Snakemake workflow, end to end, on a tiny configuration of the sample slice."""

import json
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_tiny_workflow_runs_every_stage_to_the_report(tmp_path):
    results = tmp_path / "results"
    # as the Snakemake workflow catalogue's CI runs it: from the root, in .test
    command = [sys.executable, "-m", "snakemake", "-j2", "--directory", ".test",
               "--config", f"results_dir={results}", "--quiet", "rules"]
    done = subprocess.run(command, capture_output=True, text=True, timeout=1500, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-3000:]
    sample = results / "mortar"
    # D20 has two replicates (.test/config: loading axes 0 and 90 degrees, pack seeds 0 and
    # 1: the second is cut from another matrix packed around the same grains), D30 one
    for name in ("phases.h5", "segment/overlay.png", "assembly.h5", "assembly_s1.h5",
                 "pack/s1/pack_report.json", "specimen_D20_a000_s0.h5",
                 "specimen_D20_a090_s1.h5", "D20_a000_s0/sim.h5", "D20_a090_s1/metrics.json",
                 "D30/metrics.json"):
        assert (sample / name).is_file(), name
    assert not (sample / "specimen_D20.h5").exists()
    with h5py.File(sample / "specimen_D20_a090_s1.h5") as h5:
        assert (h5.attrs["replicate"], h5.attrs["angle_deg"], h5.attrs["seed"]) == (1, 90.0, 1)
    with h5py.File(sample / "assembly.h5") as a, h5py.File(sample / "assembly_s1.h5") as b:
        # the same grains (cluster centroids), another matrix around them
        np.testing.assert_array_equal(a["clusters/x"][()], b["clusters/x"][()])
        assert not np.array_equal(a["particles/x"][()], b["particles/x"][()])
    replicates = [json.loads((sample / f"D20_{n}/metrics.json").read_text())
                  for n in ("a000_s0", "a090_s1")]
    assert replicates[0]["sigma_max_MPa"] != replicates[1]["sigma_max_MPa"]
    assert (replicates[0]["seed"], replicates[1]["seed"]) == (0, 1)
    metrics = replicates[0]
    assert metrics["D_mm"] == pytest.approx(20.0)
    assert metrics["particles"] > 100
    assert metrics["sigma_max_MPa"] > 0.0
    pdf = results / "report.pdf"
    assert pdf.stat().st_size > 10_000
    pdfium = pytest.importorskip("pypdfium2")
    assert len(pdfium.PdfDocument(str(pdf))) >= 5


def test_the_workflow_passes_snakemakes_lint():
    done = subprocess.run([sys.executable, "-m", "snakemake", "--lint", "--quiet",
                           "--directory", str(ROOT)], capture_output=True, text=True,
                          timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]


def test_the_catalogue_dry_run_from_the_root_finds_the_snakefile_and_the_test_config(tmp_path):
    done = subprocess.run([sys.executable, "-m", "snakemake", "--directory", ".test", "-n",
                           "--quiet", "rules", "--config", f"results_dir={tmp_path}"],
                          capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    jobs = dict(line.split() for line in done.stdout.splitlines()
                if len(line.split()) == 2 and line.split()[1].isdigit())
    # .test/config: D20 twice (pack seeds 0 and 1), D30 once
    assert (jobs["cut"], jobs["pack_seed"], jobs["report"]) == ("3", "1", "1")


def _dry_run_jobs(results, *targets) -> dict:
    """``{rule: jobs}`` of a dry run of ``targets`` (the default target when none)."""
    done = subprocess.run([sys.executable, "-m", "snakemake", *targets, "-n", "--quiet",
                           "rules", "--directory", str(ROOT), "--config",
                           f"results_dir={results}"], capture_output=True, text=True,
                          timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    rows = [line.split() for line in done.stdout.splitlines()]
    return {row[0]: int(row[1]) for row in rows if len(row) == 2 and row[1].isdigit()}


def test_export_all_is_a_named_target_with_one_export_job_per_specimen(tmp_path):
    exports = _dry_run_jobs(tmp_path, "export_all")
    default = _dry_run_jobs(tmp_path)
    assert exports["export"] == default["simulate"] > 0  # one per specimen
    assert "export" not in default


def test_a_trained_segmentation_has_its_strokes_as_input_and_its_model_as_output(tmp_path):
    strokes = tmp_path / "strokes.png"
    strokes.write_bytes(b"")  # a dry run only checks that the file exists
    config = tmp_path / "trained.yaml"
    config.write_text(f"sample: data/sample/sample.yaml\nresults_dir: {tmp_path / 'results'}\n"
                      f"segment:\n  method: trained\n  strokes: {strokes}\n")
    done = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--directory", str(ROOT),
                           "--configfile", str(config), "--forcerun", "segment"],
                          capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    job = done.stdout.split("rule segment:")[1].split("rule ")[0]
    assert str(strokes) in job.split("output:")[0]
    assert "segment/model.joblib" in job.split("output:")[1]
