"""Wall time of the presets, one run at a time: what ``ctdem simulate --preset`` costs.

The trade study ranks cost by particle-steps, which do not depend on the machine's load; its
wall times come from two runs side by side on a shared VM. Issue 17 promises balanced at 3x
and fast at 10x less wall time than accurate, so this script measures the wall time itself:
each preset on the study's own specimens and configs (``results/trade``), one
``ctdem simulate --preset NAME --threads 1`` process at a time, the presets in turn and their
order rotated from pair to pair. It reports the solver's wall time (sim.h5 ``wall_s``: the
run, without Python's and Numba's start-up) and the process's, per preset and kind of disc,
the medians of the ratios accurate / preset over specimens and pairs, and checks that each
run repeats the trade study's sigma_max for that setting bit for bit.

    python benchmarks/trade/preset_wall.py ct45s0 ct45s1 rnd74s0 rnd74s1 --pairs 2

(from the repository root, after the trade study; about 15 s per CT and 40 s per random
specimen and pair on the 2-core VM).
"""

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import h5py
import yaml

ROOT = Path(__file__).resolve().parents[2]
PRESETS = ("accurate", "balanced", "fast")


def _run(spec, preset, presets_doc, out_dir):
    """One ``ctdem simulate`` process: solver and process wall [s], sigma_max [MPa]."""
    runs = ROOT / "results" / "trade" / "runs" / spec
    setting = presets_doc["presets"][preset]["setting"]
    sim = out_dir / f"{spec}_{preset}.h5"
    for old in (sim, sim.with_suffix(".ckpt.h5")):
        old.unlink(missing_ok=True)
    cmd = [sys.executable, "-m", "ctdem.cli", "simulate",
           str(ROOT / "results" / "trade" / "specimens" / f"{spec}_default.h5"),
           "-o", str(sim), "--threads", "1", "--preset", preset,
           "--config", str(runs / "reference" / "config.yaml")]
    start = time.monotonic()
    subprocess.run(cmd, check=True, capture_output=True)
    process_s = time.monotonic() - start
    with h5py.File(sim, "r") as h5:
        solver_s = float(h5.attrs["wall_s"])
    metrics = out_dir / f"{spec}_{preset}.json"
    subprocess.run([sys.executable, "-m", "ctdem.cli", "analyze", str(sim), "-o", str(metrics),
                    "--config", str(runs / "reference" / "config.yaml")],
                   check=True, capture_output=True)
    sigma = json.loads(metrics.read_text())["sigma_max_MPa"]
    study = json.loads((runs / setting / "metrics.json").read_text())["sigma_max_MPa"]
    return {"spec": spec, "kind": "ct" if spec.startswith("ct") else "random",
            "preset": preset, "setting": setting, "solver_s": solver_s,
            "process_s": process_s, "sigma_max_MPa": sigma, "same_as_study": sigma == study}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("specimens", nargs="+", help="trade specimens, e.g. ct45s0 rnd74s0")
    parser.add_argument("--pairs", type=int, default=2, help="runs of each preset")
    parser.add_argument("--json", help="write every run here")
    args = parser.parse_args(argv)
    presets_doc = yaml.safe_load((ROOT / "src" / "ctdem" / "dem" / "presets.yaml").read_text())
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.pairs):
            order = PRESETS[k % 3:] + PRESETS[:k % 3]
            for spec in args.specimens:
                for preset in order:
                    rows.append(_run(spec, preset, presets_doc, Path(tmp)))
                    print(json.dumps(rows[-1]), flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    print("\n| kind | preset | setting | runs | solver wall median (s) | process wall median (s) "
          "| accurate / preset, solver wall: median (range) | accurate / preset, process wall "
          "| repeats the study's sigma_max |")
    print("|---|---|---|---|---|---|---|---|---|")
    for kind in ("ct", "random"):
        for preset in PRESETS:
            mine = [r for r in rows if r["kind"] == kind and r["preset"] == preset]
            if not mine:
                continue
            ratios = {"solver_s": [], "process_s": []}
            for r in mine:
                acc = [a for a in rows if a["spec"] == r["spec"] and a["preset"] == "accurate"]
                for key in ratios:
                    ratios[key].append(statistics.median(a[key] for a in acc) / r[key])
            print(f"| {kind} | {preset} | {mine[0]['setting']} | {len(mine)} | "
                  f"{statistics.median(r['solver_s'] for r in mine):.2f} | "
                  f"{statistics.median(r['process_s'] for r in mine):.2f} | "
                  f"{statistics.median(ratios['solver_s']):.2f} "
                  f"({min(ratios['solver_s']):.2f}-{max(ratios['solver_s']):.2f}) | "
                  f"{statistics.median(ratios['process_s']):.2f} | "
                  f"{sum(r['same_as_study'] for r in mine)} of {len(mine)} |")


if __name__ == "__main__":
    main()
