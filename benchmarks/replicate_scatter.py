"""The scatter of sigma_max over replicates of one diameter, for each of several loadings.

Replicate k of n is the disc of the sample's assembly loaded along the diameter at k 180/n
degrees from the slice's vertical (``specimen.replicates``' rule): the same slice, another
specimen.  Each replicate is cut, simulated and analysed by the ``ctdem`` verbs in its own
process, two at a time; per loading the script prints n, mean, sd, the coefficient of
variation and the 95 % confidence interval of the mean of sigma_max (Student t), the failure
modes, and the median wall time of a run, and writes one CSV row per run.

    python benchmarks/replicate_scatter.py ASSEMBLY.h5 [--diameter-mm 35] [--replicates 8]
        [--loadings strips rod] [--config config/config.yaml] [--out DIR] [--jobs 2]

ASSEMBLY.h5 is the packed sample (``results/mortar/assembly.h5`` after ``snakemake -j2``).
"""

import argparse
import csv
import json
import statistics
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import yaml

from ctdem.report.statistics import summarize


def run_one(assembly, config, out_dir, diameter_mm, angle_deg):
    """Cut, simulate and analyse one replicate; its metrics.json as a dict."""
    name = f"D{diameter_mm:g}_a{angle_deg:06.2f}"
    run_dir = out_dir / name
    run_dir.mkdir(parents=True, exist_ok=True)
    metrics = run_dir / "metrics.json"
    if not metrics.exists():
        log = open(run_dir / "log", "w")
        for argv in (["cut", str(assembly), "--diameter-mm", f"{diameter_mm:g}", "--angle-deg",
                      f"{angle_deg:g}", "-o", str(run_dir / "specimen.h5")],
                     ["simulate", str(run_dir / "specimen.h5"), "-o", str(run_dir / "sim.h5")],
                     ["analyze", str(run_dir / "sim.h5"), "-o", str(metrics)]):
            subprocess.run([sys.executable, "-m", "ctdem.cli", *argv, "--config", str(config)],
                           check=True, stdout=log, stderr=subprocess.STDOUT)
    return json.loads(metrics.read_text())


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("assembly", type=Path)
    parser.add_argument("--diameter-mm", type=float, default=35.0)
    parser.add_argument("--replicates", type=int, default=8)
    parser.add_argument("--loadings", nargs="+", default=["strips", "rod"])
    parser.add_argument("--config", type=Path, default=Path("config/config.yaml"))
    parser.add_argument("--out", type=Path, default=Path("benchmarks/out/replicate_scatter"))
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    base = yaml.safe_load(args.config.read_text())
    rows = []
    for loading in args.loadings:
        out_dir = args.out / loading
        out_dir.mkdir(parents=True, exist_ok=True)
        cfg = dict(base, specimen=dict(base.get("specimen", {}), loading=loading,
                                       replicates=1))
        config = out_dir / "config.yaml"
        config.write_text(yaml.safe_dump(cfg))
        angles = [k * 180.0 / args.replicates for k in range(args.replicates)]
        with ThreadPoolExecutor(args.jobs) as pool:
            runs = list(pool.map(lambda a: run_one(args.assembly, config, out_dir,
                                                   args.diameter_mm, a), angles))
        for angle, m in zip(angles, runs):
            rows.append({"loading": loading, "D_mm": args.diameter_mm, "angle_deg": angle,
                         "sigma_max_MPa": m["sigma_max_MPa"], "failure_mode": m["failure_mode"],
                         "loader_share_peak": m["failure"]["loader_share_peak"],
                         "central_share_peak": m["failure"]["central_share_peak"],
                         "damping_share_peak": m["energy_shares_peak"]["damping"],
                         "fpz_width_mm": m["fpz_width_mm"], "cmod_peak_mm": m["cmod_peak_mm"],
                         "wall_s": m["wall_s"]})
        s = summarize([m["sigma_max_MPa"] for m in runs])
        modes = {mode: sum(m["failure_mode"] == mode for m in runs)
                 for mode in sorted({m["failure_mode"] for m in runs})}
        wall = statistics.median(m["wall_s"] for m in runs)
        print(f"{loading}: D = {args.diameter_mm:g} mm, n = {s.n}, sigma_max mean "
              f"{s.mean:.3f} MPa, sd {s.sd:.3f} MPa (CV {100 * s.sd / s.mean:.1f} %), 95 % CI "
              f"{s.ci_low:.3f}-{s.ci_high:.3f} MPa; modes {modes}; median run {wall:.0f} s",
              flush=True)
    with open(args.out / "replicate_scatter.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


if __name__ == "__main__":
    main()
