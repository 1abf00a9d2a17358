"""The workflow loses nothing: a kill -9 at any point, or a changed setting, reruns to the end.

The tiny workflow (one D = 20 mm disc of the sample slice) runs once cleanly; then it is killed
with SIGKILL (the whole process group: Snakemake and its jobs) at three points, after the
packing, in the middle of the simulation (once a wall-time checkpoint exists) and while the
report is written, and each time rerun with ``snakemake -j2`` alone (after Snakemake's own
``--unlock`` when the kill left its lock): every dataset of sim.h5 and every metric must be
the clean run's, bit for bit.  Then one setting of the solver changes and the rerun must
finish, setting the old checkpoint aside.
"""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
import yaml

from h5_helpers import datasets

ROOT = Path(__file__).resolve().parents[1]
#: a quarter of the default CMOD rate, so that the simulation lasts a few seconds on any CPU
#: (at 2 mm/s it took 0.8 s on a fast VM, less than one checkpoint interval) and the kill can
#: land between its first wall-time checkpoint and the end
TINY_DEM = {"checkpoint_every_s": 0.25, "cmod_rate_m_s": 0.0005}
TINY = {"samples": "config/samples.tsv", "specimen": {"diameters_mm": [20], "replicates": 1},
        "dem": TINY_DEM}
#: metrics that are wall-clock times or paths, not results
VOLATILE = {"wall_s", "sim_file", "sim_sha256"}


def _command(results, configfile):
    return [sys.executable, "-m", "snakemake", "-j2", "--directory", str(ROOT),
            "--configfile", str(configfile), "--config", f"results_dir={results}", "--quiet",
            "rules"]


def _config(tmp_path, name, **sections):
    path = tmp_path / name
    path.write_text(yaml.safe_dump({**TINY, **sections}))
    return path


def _finish(command):
    """Run the workflow to its end: alone, or after ``--unlock`` when a kill left the lock."""
    done = subprocess.run(command, capture_output=True, text=True, timeout=900)
    if done.returncode != 0 and "cannot be locked" in done.stderr + done.stdout:
        subprocess.run(command + ["--unlock"], capture_output=True, text=True, timeout=120,
                       check=True)
        done = subprocess.run(command, capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr[-3000:]


def _kill_when(command, marker: Path, predicate=lambda: True, timeout_s=600):
    """Start the workflow and SIGKILL its process group once ``marker`` exists."""
    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and proc.poll() is None:
        if marker.exists() and predicate():
            break
        time.sleep(0.05)
    finished = proc.poll() is not None
    if not finished:
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    return not finished


def _results(results):
    sample = results / "mortar"
    metrics = json.loads((sample / "D20/metrics.json").read_text())
    return (datasets(sample / "D20/sim.h5"),
            {k: v for k, v in metrics.items() if k not in VOLATILE})


def _same(a, b):
    sims_a, metrics_a = a
    sims_b, metrics_b = b
    assert sims_a.keys() == sims_b.keys()
    for name in sims_a:
        assert np.array_equal(sims_a[name], sims_b[name], equal_nan=True), name
    assert metrics_a == metrics_b


@pytest.mark.slow
def test_kill_9_at_any_point_then_rerun_gives_the_clean_bits(tmp_path):
    configfile = _config(tmp_path, "tiny.yaml")
    clean = tmp_path / "clean"
    _finish(_command(clean, configfile))
    reference = _results(clean)
    assert (clean / "mortar" / "report.pdf").is_file()

    sample = lambda results: results / "mortar"  # noqa: E731
    points = {
        "after the packing": lambda r: (sample(r) / "assembly.h5", lambda: True),
        "mid-simulation": lambda r: (sample(r) / "D20/sim.ckpt.h5",
                                     lambda: not (sample(r) / "D20/sim.h5").exists()),
        "while reporting": lambda r: (sample(r) / "D20/metrics.json", lambda: True),
    }
    for name, where in points.items():
        results = tmp_path / name.replace(" ", "_")
        marker, ready = where(results)
        killed = _kill_when(_command(results, configfile), marker, ready)
        assert killed, f"the workflow ended before the kill point {name!r}"
        _finish(_command(results, configfile))
        _same(_results(results), reference)
        assert (results / "mortar" / "report.pdf").is_file()


@pytest.mark.slow
def test_a_changed_setting_reruns_cleanly(tmp_path):
    results = tmp_path / "results"
    _finish(_command(results, _config(tmp_path, "a.yaml")))
    damped = _config(tmp_path, "b.yaml", dem={**TINY_DEM, "damping": 0.1})
    _finish(_command(results, damped))
    run = results / "mortar" / "D20"
    assert list(run.glob("sim.ckpt.set-aside-*.h5")), "the old checkpoint was not set aside"
    with h5py.File(run / "sim.h5") as h5:
        assert json.loads(h5.attrs["parameters"])["dem"]["damping"] == pytest.approx(0.1)
