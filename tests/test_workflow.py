"""The real Snakemake workflow, end to end, on a tiny configuration of the sample slice."""

import importlib.util
import json
import re
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml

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


#: A sweep of 10 diameters x 20 loading axes (9 degrees apart): 200 specimens, each cut,
#: simulated and analysed, 604 jobs with segment, pack, report and all.
SWEEP = {"sample": "data/sample/sample.yaml",
         "specimen": {"diameters_mm": [20, 25, 30, 35, 40, 45, 50, 55, 60, 70], "replicates": 20}}


def _job_blocks(stdout, rule):
    """``{name: (threads, {resource: value})}`` of every job of ``rule`` a dry run printed."""
    jobs = {}
    for block in stdout.split(f"rule {rule}:")[1:]:
        block = block.split("Shell command")[0]
        name = re.search(r"wildcards: name=(\S+)", block)[1]
        threads = re.search(r"threads: (\d+)", block)
        resources = dict(item.split("=", 1) for item in
                         re.search(r"resources: (.*)", block)[1].split(", "))
        jobs[name] = (int(threads[1]) if threads else 1, resources)
    return jobs


def test_a_slurm_dry_run_of_a_200_specimen_sweep_asks_the_cost_models_resources(tmp_path):
    import ctdem.costs
    from ctdem.config import validate_config
    from ctdem.specimen.replicates import find_replicate

    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(yaml.safe_dump(SWEEP))
    # without snakemake-executor-plugin-slurm (not a dependency) the profile's `executor:
    # slurm` is not a choice; a dry run submits nothing, so the dryrun executor stands in
    executor = ([] if importlib.util.find_spec("snakemake_executor_plugin_slurm")
                else ["--executor", "dryrun"])
    started = time.monotonic()
    done = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--profile",
                           "profiles/slurm", *executor, "--configfile", str(sweep), "--config",
                           f"results_dir={tmp_path / 'results'}"],
                          capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    assert time.monotonic() - started < 60
    counts = {row[0]: int(row[1]) for row in map(str.split, done.stdout.splitlines())
              if len(row) == 2 and row[1].isdigit()}
    assert counts["total"] == 604 and counts["simulate"] == counts["cut"] == 200
    # the profile batches cut jobs 20 and analyze jobs 40 to a Slurm job
    assert done.stdout.count("Group job cut_batch") == 10
    assert done.stdout.count("Group job analyze_batch") == 5
    config = validate_config({**SWEEP, "results_dir": str(tmp_path / "results")})
    jobs = _job_blocks(done.stdout, "simulate")
    assert len(jobs) == 200
    for name, (threads, resources) in jobs.items():
        d = find_replicate(config, name).diameter_mm
        assert threads == ctdem.costs.simulate_threads(d, config), name
        assert int(resources["mem_mb"]) == ctdem.costs.simulate_mem_mb(d, config), name
        assert int(resources["runtime"]) == ctdem.costs.simulate_runtime_min(d, config), name
    assert {threads for threads, _ in jobs.values()} == {1, 2}  # D = 70 mm runs in parallel


def test_rule_simulate_resumes_from_a_checkpoint_snakemake_does_not_delete(tmp_path, monkeypatch):
    import runpy
    from types import SimpleNamespace

    import ctdem.dem
    from ctdem.dem import checkpoint_path

    sim = tmp_path / "D20" / "sim.h5"
    sim.parent.mkdir()
    checkpoint_path(sim).write_bytes(b"left by a job killed at its time limit")
    calls = []
    monkeypatch.setattr(ctdem.dem, "run", lambda *args, **kwargs: calls.append((args, kwargs)))
    job = SimpleNamespace(log=[str(tmp_path / "simulate.log")], threads=1,
                          input=SimpleNamespace(specimen="specimen_D20.h5"),
                          output=SimpleNamespace(sim=str(sim)),
                          params=SimpleNamespace(config={}))
    runpy.run_path(str(ROOT / "workflow/scripts/simulate.py"), init_globals={"snakemake": job})
    (_, output, _), kwargs = calls[0]
    assert output == str(sim)
    assert kwargs == {"resume": True, "foreign_checkpoint": "set_aside"}
    # the checkpoint is no output of the rule: a failed or incomplete job's outputs are
    # deleted by Snakemake, the checkpoint stays for the rerun
    done = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--directory", ".test",
                           "--config", f"results_dir={tmp_path}"],
                          capture_output=True, text=True, timeout=300, cwd=ROOT)
    outputs = re.findall(r"output: (.*)", done.stdout)
    assert any(line.endswith("/sim.h5") for line in outputs)
    assert not any("ckpt" in line for line in outputs)
