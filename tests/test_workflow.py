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
import pandas as pd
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
    # one report per sample, and the size-effect table across the samples
    pdf = sample / "report.pdf"
    assert pdf.stat().st_size > 10_000
    assert (sample / "tables/size_effect_statistics.csv").is_file()
    replicates = pd.read_csv(results / "replicates.csv")
    assert sorted(replicates["specimen"]) == ["D20_a000_s0", "D20_a090_s1", "D30"]
    assert set(replicates["sample"]) == {"mortar"} and replicates["slice"].isna().all()
    pooled = pd.read_csv(results / "size_effect.csv")
    assert pooled["D_mm"].tolist() == [20, 30] and pooled["replicates"].tolist() == [2, 1]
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


#: A sweep block of 5 diameters x 10 replicates (loading axes 18 degrees apart) x 2 presets x
#: 2 material sets: 50 specimens, each cut once, 200 simulations and analyses, 458 jobs with
#: segment, pack, the 4 reports (one per point), the table across samples and all.
SWEEP = {"samples": "config/samples.tsv",
         "sweep": {"diameters_mm": [20, 30, 45, 60, 70], "replicates": 10,
                   "presets": ["fast", "accurate"],
                   "material_sets": {"paper": {}, "stiff-itz": {"itz_E_GPa": 30.0}}}}


def _job_blocks(stdout, rule):
    """``{(point, name): (threads, {resource: value}, output)}`` of every job of ``rule``
    a dry run printed."""
    jobs = {}
    for block in stdout.split(f"rule {rule}:")[1:]:
        block = block.split("Shell command")[0]
        point = re.search(r"point=([^,\s]+)", block)
        name = re.search(r"name=(\S+)", block)[1]
        threads = re.search(r"threads: (\d+)", block)
        resources = dict(item.split("=", 1) for item in
                         re.search(r"resources: (.*)", block)[1].split(", "))
        output = re.search(r"output: (.*)", block)[1]
        jobs[(point[1] if point else None, name)] = (int(threads[1]) if threads else 1,
                                                      resources, output)
    return jobs


def _slurm_dry_run(tmp_path, configuration):
    """A dry run with the slurm profile: its stdout, in under a minute."""
    configfile = tmp_path / "sweep.yaml"
    configfile.write_text(yaml.safe_dump(configuration))
    # without snakemake-executor-plugin-slurm (not a dependency) the profile's `executor:
    # slurm` is not a choice; a dry run submits nothing, so the dryrun executor stands in
    executor = ([] if importlib.util.find_spec("snakemake_executor_plugin_slurm")
                else ["--executor", "dryrun"])
    started = time.monotonic()
    done = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--profile",
                           "profiles/slurm", *executor, "--configfile", str(configfile),
                           "--config", f"results_dir={tmp_path / 'results'}"],
                          capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    assert time.monotonic() - started < 60
    return done.stdout


def test_a_slurm_dry_run_of_a_200_simulation_sweep_asks_the_cost_models_resources(tmp_path):
    import ctdem.costs
    from ctdem.config import validate_config
    from ctdem.sweep import check_sweep, points

    stdout = _slurm_dry_run(tmp_path, SWEEP)
    counts = {row[0]: int(row[1]) for row in map(str.split, stdout.splitlines())
              if len(row) == 2 and row[1].isdigit()}
    # config/config.yaml gives each replicate its own matrix: 9 more packs for 10 replicates
    assert counts["total"] == 467 and counts["cut"] == 50 and counts["pack_seed"] == 9
    assert counts["simulate_point"] == counts["analyze_point"] == 200
    assert counts["report_point"] == 4 and counts["size_effect"] == 1
    assert "simulate" not in counts  # no run outside the sweep's points
    # the profile batches cut jobs 20 and analyze jobs 40 to a Slurm job
    assert stdout.count("Group job cut_batch") == 3
    assert stdout.count("Group job analyze_batch") == 5
    config = validate_config({**SWEEP, "results_dir": str(tmp_path / "results")})
    folders = ["_".join(f"{key}~{value}" for key, value in point.items())
               for point in points(config)]
    point_configs = dict(zip(folders, check_sweep(config, 1)))
    assert folders == ["preset~fast_material~paper", "preset~fast_material~stiff-itz",
                       "preset~accurate_material~paper", "preset~accurate_material~stiff-itz"]
    jobs = _job_blocks(stdout, "simulate_point")
    assert len(jobs) == 200 and {point for point, _ in jobs} == set(folders)
    for (point, name), (threads, resources, output) in jobs.items():
        d = float(re.match(r"D(\d+)", name)[1])
        assert output == f"{tmp_path}/results/mortar/{point}/{name}/sim.h5"
        assert threads == ctdem.costs.simulate_threads(d, point_configs[point]), name
        assert int(resources["mem_mb"]) == ctdem.costs.simulate_mem_mb(d, point_configs[point])
        assert int(resources["runtime"]) == ctdem.costs.simulate_runtime_min(
            d, point_configs[point]), (point, name)
    assert {threads for threads, _, _ in jobs.values()} == {1, 2}  # D = 70 mm runs in parallel
    runtimes = {point: int(jobs[(point, "D45_a036_s2")][1]["runtime"]) for point in folders}
    assert runtimes["preset~fast_material~paper"] < runtimes["preset~accurate_material~paper"]
    assert runtimes["preset~accurate_material~paper"] < \
        runtimes["preset~accurate_material~stiff-itz"]  # stiffer ITZ, smaller time step


def _dry_run_outputs(results, *configfiles, config=()):
    """``(rule, output paths)`` of every job a dry run of ``configfiles`` (and ``--config``
    items ``config``) would run."""
    done = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--directory", str(ROOT),
                           "--configfile", *map(str, configfiles), "--config",
                           f"results_dir={results}", *config], capture_output=True, text=True,
                          timeout=300, cwd=ROOT)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    jobs = []
    for block in done.stdout.split("\nrule ")[1:]:
        output = re.search(r"output: (.*)", block)
        jobs.append((block.split(":")[0], output[1].split(", ") if output else []))
    return jobs


def test_two_results_dirs_keep_their_own_logs(tmp_path):
    # every job's log and benchmark file lies under its results_dir, so two studies of the
    # same sample (the same job names) write none of each other's
    logs = {}
    for study in ("one", "two"):
        results = tmp_path / study
        done = subprocess.run([sys.executable, "-m", "snakemake", "-n", "--forceall",
                               "--directory", str(ROOT), "--config", f"results_dir={results}"],
                              capture_output=True, text=True, timeout=300, cwd=ROOT)
        assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
        logs[study] = {Path(path) for paths in re.findall(r"^\s+(?:log|benchmark): (.*)$",
                                                          done.stdout, re.MULTILINE)
                       for path in paths.split(", ")}
        assert {"simulate", "analyze", "report"} <= {path.parent.name for path in logs[study]}
        assert all(path.is_relative_to(results / "logs") for path in logs[study])
    assert not logs["one"] & logs["two"]


def test_sweeps_never_write_each_others_files_and_a_larger_sweep_reruns_only_the_new(tmp_path):
    results = tmp_path / "results"
    small = {"sweep": {"diameters_mm": [20], "replicates": 2, "presets": ["fast"],
                       "material_sets": {"paper": {}}}}
    large = {"sweep": {"diameters_mm": [20, 30], "replicates": 2, "presets": ["fast", "none"],
                       "material_sets": {"paper": {}}}}
    for name, sweep in (("small.yaml", small), ("large.yaml", large)):
        (tmp_path / name).write_text(yaml.safe_dump(sweep))
    before = _dry_run_outputs(results, tmp_path / "small.yaml")
    made = [Path(path) for _, paths in before for path in paths]
    assert len(made) == len(set(made))
    for path in made:  # the small sweep, as if it had run
        if path.suffix:
            path.parent.mkdir(parents=True, exist_ok=True)
            path.write_bytes(b"")
        else:
            path.mkdir(parents=True, exist_ok=True)
    after = _dry_run_outputs(results, tmp_path / "large.yaml")
    rerun = {path for _, paths in after for path in map(Path, paths)}
    # the table across samples and the report of the old point (now with D30) take the new
    # runs; every file of a specimen of the small sweep stays
    old_point = results / "mortar" / "preset~fast_material~paper"
    assert rerun & set(made) == {results / "size_effect.csv", results / "replicates.csv",
                                 old_point / "report.pdf", old_point / "tables",
                                 old_point / "figures"}
    sims = sorted(str(path.relative_to(results)) for path in rerun if path.name == "sim.h5")
    assert sims == sorted(f"mortar/{point}/{name}/sim.h5"
                          for point in ("preset~fast_material~paper", "preset~none_material~paper")
                          for name in ("D20_a000_s0", "D20_a090_s1", "D30_a000_s0", "D30_a090_s1")
                          if (point, name[:3]) != ("preset~fast_material~paper", "D20"))
    assert {rule for rule, _ in after if rule.startswith("cut")} == {"cut"}
    assert sum(rule == "cut" for rule, _ in after) == 2  # D30 only: D20 is cut for both


def test_the_bundled_sweep_runs_every_point_of_its_block(tmp_path):
    jobs = [rule for rule, _ in _dry_run_outputs(tmp_path / "results",
                                                  ROOT / "config/sweep.yaml")]
    # 3 diameters x 3 replicates, cut once; x 2 presets x 2 material sets
    assert (jobs.count("cut"), jobs.count("simulate_point"), jobs.count("report_point")) == \
        (9, 36, 4)


def test_the_slices_of_one_scan_are_samples_of_one_series_with_a_report_each(tmp_path):
    stack = tmp_path / "scan.tif"
    stack.write_bytes(b"")  # the dry run only checks that it exists
    sheet = tmp_path / "samples.tsv"
    sheet.write_text("sample\timage\tpixel_size_mm\tslice\tseries\tsource\tlicence\n"
                     + "".join(f"scan-z{k:03d}\t{stack}\t0.1\t{k}\tscan\tlab\tCC0\n"
                               for k in (20, 60, 100)))
    jobs = _dry_run_outputs(tmp_path / "results", _write(tmp_path, {
        "samples": str(sheet), "specimen": {"diameters_mm": [30], "replicates": 2}}))
    rules = [rule for rule, _ in jobs]
    assert (rules.count("segment"), rules.count("simulate"), rules.count("report")) == (3, 6, 3)
    outputs = {path for _, paths in jobs for path in paths}
    for k in (20, 60, 100):
        assert f"{tmp_path}/results/scan-z{k:03d}/report.pdf" in outputs
        assert f"{tmp_path}/results/scan-z{k:03d}/D30_a090_s1/sim.h5" in outputs
    assert rules.count("size_effect") == 1


def _write(tmp_path, configuration, name="config.yaml"):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(configuration))
    return path


HEADER = "sample\timage\tpixel_size_mm\tsource\tlicence"
IMAGE = ROOT / "data/sample/mortier_2d.pgm"


@pytest.mark.parametrize("sheet, configuration, words", [
    ([f"sample\timage\tsource\tlicence", f"a\t{IMAGE}\tlab\tCC0"], {},
     "samples.tsv: pixel_size_mm: column missing; add it to the header row"),
    ([HEADER, f"a\t{IMAGE}\t0.2\tlab\tCC0", f"a\t{IMAGE}\t0.2\tlab\tCC0"], {},
     "samples.tsv: sample (line 3): 'a' already names the sample of line 2; give every row"),
    ([HEADER, f"a\t{IMAGE}\t0.2mm\tlab\tCC0"], {},
     "samples.tsv: pixel_size_mm (line 2): '0.2mm' is not a number; write a number"),
    ([HEADER, "a\tno/such/scan.tif\t0.2\tlab\tCC0"], {},
     "samples.tsv: image (line 2): no/such/scan.tif not found"),
    ([HEADER, f"a\t{IMAGE}\t0.2\tlab\tCC0"], {"specimen": {"spares": -1}},
     "config.yaml + config/config.yaml: specimen.spares: -1 is less than the minimum of 0"),
    ([HEADER, f"a\t{IMAGE}\t0.2\tlab\tCC0", f"b\t{IMAGE}\t0.2\tlab\tCC0"],
     {"sweep": {"diameters_mm": [20, 30], "replicates": 10, "presets": ["fast", "accurate"],
                "max_simulations": 79}},
     "config.yaml + config/config.yaml: sweep.max_simulations: 2 samples x 20 specimens x 2 "
     "presets = 80 simulations, above the limit 79; sweep fewer values, or raise"),
])
def test_bad_input_stops_the_workflow_before_any_job_with_one_line_and_exit_code_2(
        tmp_path, sheet, configuration, words):
    (tmp_path / "samples.tsv").write_text("\n".join(sheet) + "\n")
    configfile = _write(tmp_path, {"samples": str(tmp_path / "samples.tsv"), **configuration})
    results = tmp_path / "results"
    done = subprocess.run([sys.executable, "-m", "snakemake", "-j1", "--directory", str(ROOT),
                           "--configfile", str(configfile), "--config",
                           f"results_dir={results}"], capture_output=True, text=True,
                          timeout=300, cwd=ROOT)
    assert done.returncode == 2, done.stdout[-3000:] + done.stderr[-3000:]
    errors = [line for line in (done.stdout + done.stderr).splitlines() if "error" in line]
    assert len(errors) == 1 and errors[0].startswith("snakemake: error: ")
    assert words in errors[0]
    assert "Traceback" not in done.stderr and not results.exists()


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


@pytest.mark.slow
def test_a_random_mesostructure_sample_with_its_own_config_runs_to_its_report(tmp_path):
    """A samples-sheet row with image random and its own config file (the paper study's size
    series, config/paper.yaml, at D = 20 mm): one disc packed per specimen diameter and pack
    seed, the sample's own loading and material, its report and the table across samples."""
    own = _write(tmp_path, {"specimen": {"diameters_mm": [20], "replicates": 2,
                                         "replicate_seeds": [0, 1], "loading": "plates",
                                         "cmod_kind": "spheres", "spares": 0},
                            "material": {"matrix_T_MPa": 40.0, "itz_T_MPa": 36.0}},
                 name="random.yaml")
    sheet = tmp_path / "samples.tsv"
    sheet.write_text("sample\timage\tpixel_size_mm\tconfig\tsource\tlicence\n"
                     f"rnd\trandom\t\t{own}\tctdem pack --random\tgenerated\n")
    study = yaml.safe_load((ROOT / "config/paper.yaml").read_text())
    configfile = _write(tmp_path, {"samples": str(sheet), "pack": study["pack"],
                                   "dem": {"control": "velocity", "velocity_m_s": 0.05,
                                           "stop_fraction": 0.5}})
    results = tmp_path / "results"
    done = subprocess.run([sys.executable, "-m", "snakemake", "-j2", "--directory", str(ROOT),
                           "--configfile", str(configfile), "--config",
                           f"results_dir={results}", "--quiet", "rules"],
                          capture_output=True, text=True, timeout=1500, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-3000:]
    sample = results / "rnd"
    assert not (sample / "phases.h5").exists()  # no image: nothing segmented
    with h5py.File(sample / "assembly_D20_s0.h5") as a, \
            h5py.File(sample / "assembly_D20_s1.h5") as b:
        assert not np.array_equal(a["particles/x"][()], b["particles/x"][()])
    runs = [json.loads((sample / f"D20_a000_s{k}/metrics.json").read_text()) for k in (0, 1)]
    assert [m["seed"] for m in runs] == [0, 1]
    assert all(m["sigma_max_MPa"] > 0 for m in runs)
    with h5py.File(sample / "specimen_D20_a000_s0.h5") as h5:
        assert h5["loading"].attrs["kind"] == "plates" and h5.attrs["mesostructure"] == "random"
    assert (sample / "report.pdf").stat().st_size > 10_000
    pooled = pd.read_csv(results / "size_effect.csv")
    assert pooled["replicates"].tolist() == [2]


def test_the_paper_study_plans_both_series_with_their_own_specimens(tmp_path):
    """config/paper.yaml: the CT series (D50, D150 x 3 axes; D50 x 3 at d_min 0.10) segmented
    from the mirrored slice, and the random size series (4 diameters x 3 pack seeds) packed
    per disc; a report per series with the paper's numbers beside it."""
    results = tmp_path / "results"
    jobs = _dry_run_outputs(results, ROOT / "config/paper.yaml")
    rules = [rule for rule, _ in jobs]
    assert (rules.count("segment"), rules.count("pack"), rules.count("pack_random")) == (2, 2, 12)
    assert (rules.count("cut"), rules.count("simulate"), rules.count("report")) == (21, 21, 3)
    outputs = {path for _, paths in jobs for path in paths}
    for path in ("ct/D150_a060_s0/sim.h5", "ct-dmin0.10/D50_a120_s0/sim.h5",
                 "random/assembly_D290_s2.h5", "random/D74_a000_s1/sim.h5", "random/report.pdf"):
        assert f"{results}/{path}" in outputs, path
    assert not any("random/phases.h5" in path for path in outputs)  # no image, no segment


@pytest.mark.parametrize("configfiles, config, counts", [
    (("config/paper.yaml",), ("samples=config/paper/resolution.tsv",),
     {"segment": 4, "pack": 4, "cut": 12, "simulate": 12, "report": 4}),
    (("config/paper.yaml",), ("samples=config/paper/random-strips.tsv",),
     {"pack_random": 17, "cut": 17, "simulate": 17, "report": 1}),
    (("config/paper.yaml", "config/paper/radius-length.yaml"), (),
     {"segment": 2, "pack_random": 12, "cut": 21, "simulate": 21, "report": 3}),
])
def test_the_paper_studys_variants_plan_their_specimens(tmp_path, configfiles, config, counts):
    """The sheets and overlays beside config/paper.yaml that BENCHMARKS.md's paper sections
    were run from: four resolutions of the CT series' D50 discs, the random series under
    strips, and the whole study under bond_capacity radius_length."""
    rules = [rule for rule, _ in _dry_run_outputs(tmp_path / "results",
                                                   *(ROOT / f for f in configfiles),
                                                   config=config)]
    assert {rule: rules.count(rule) for rule in counts} == counts


@pytest.mark.slow
def test_spares_stand_in_for_the_tests_the_fit_leaves_out_round_by_round(tmp_path):
    """Every run stopped by dem.max_steps before its peak is incomplete, so the fit takes
    none: two replicates, three spares per diameter. Round 1 replaces both replicates (at
    their axes, from pack seed 1), round 2 the first spare (seed 2), and round 3 has none
    left; each spare is cut, run and reported like a replicate."""
    configfile = _write(tmp_path, {"specimen": {"diameters_mm": [20], "replicates": 2,
                                                "replicate_angles_deg": [0, 90],
                                                "replicate_seeds": None, "spares": 3},
                                   "dem": {"max_steps": 2000}})
    results = tmp_path / "results"
    done = subprocess.run([sys.executable, "-m", "snakemake", "-j2", "--directory", ".test",
                           "--quiet", "rules", "--configfile", str(configfile), "--config",
                           f"results_dir={results}"],
                          capture_output=True, text=True, timeout=1500, cwd=ROOT)
    assert done.returncode == 0, done.stderr[-3000:]
    sample = results / "mortar"
    rounds = [json.loads((sample / f"spares/round{k}.json").read_text()) for k in (1, 2, 3)]
    assert [r["spares"] for r in rounds] == [["D20_a000_s1", "D20_a090_s1"], ["D20_a000_s2"],
                                            []]
    assert rounds[1]["replaces"] == {"D20_a000_s2": "D20_a000_s1"}
    assert not (sample / "spares/round4.json").exists()
    for name in ("D20_a000_s1", "D20_a090_s1", "D20_a000_s2"):
        metrics = json.loads((sample / f"{name}/metrics.json").read_text())
        assert metrics["complete"] is False and metrics["stop_reason"] == "max_steps"
    with h5py.File(sample / "specimen_D20_a090_s1.h5") as h5:
        assert (h5.attrs["replicate"], h5.attrs["angle_deg"], h5.attrs["seed"]) == (1, 90.0, 1)
    replicates = pd.read_csv(results / "replicates.csv")
    assert replicates["specimen"].tolist() == ["D20_a000_s0", "D20_a090_s0", "D20_a000_s1",
                                               "D20_a090_s1", "D20_a000_s2"]
    assert not replicates["fitted"].any()
    pdfium = pytest.importorskip("pypdfium2")
    first = " ".join(pdfium.PdfDocument(str(sample / "report.pdf"))[0].get_textpage()
                     .get_text_range().split())
    assert ("Spares (specimen.spares) stand in for them: D20_a000_s1 for D20_a000_s0, "
            "D20_a090_s1 for D20_a090_s0, D20_a000_s2 for D20_a000_s1.") in first
