"""The damping share of the work at the peak against the bonds broken before it.

For each metrics.json: the run, its diameter, its loading velocity (from sim.h5's parameters
where the run's metrics name it), the bonds broken up to the peak per 1000 particles, the
shares of the work at the peak lost to damping and to removed bonds, the failure mode and
the quasi-static verdict; then, per diameter, the correlation of the damping share with the
bonds broken per 1000 particles and the least-squares line through them (BENCHMARKS.md, "the
damping share at the peak follows the cracking before it").

    python benchmarks/damping_share.py results/paper/ct/D150*/metrics.json /tmp/rate/*/metrics.json
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from ctdem.formats.metrics import load_metrics
from ctdem.formats.sim import load_sim


def velocity_m_s(metrics) -> float:
    """The top's velocity of a velocity-controlled run (NaN for another control)."""
    sim_path = Path(metrics["_path"]).parent / (metrics.get("sim_file") or "sim.h5")
    if not sim_path.is_file():
        return float("nan")
    dem = json.loads(load_sim(sim_path).attrs["parameters"])["dem"]
    return float(dem["velocity_m_s"]) if dem["control"] == "velocity" else float("nan")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("metrics", nargs="+", type=Path)
    args = parser.parse_args(argv)
    print("| run | D (mm) | velocity (m/s) | broken up to the peak per 1000 particles | damping "
          "share at the peak (%) | removed share (%) | failure mode | quasi-static |")
    print("|---|---|---|---|---|---|---|---|")
    by_diameter = {}
    for path in args.metrics:
        m = load_metrics(path)
        per_1000 = 1e3 * m["broken_bonds_peak"] / m["particles"]
        damping = 100.0 * m["energy_shares_peak"]["damping"]
        by_diameter.setdefault(m["D_mm"], []).append((per_1000, damping))
        print(f"| {path.parent.parent.name}/{path.parent.name} | {m['D_mm']:g} | "
              f"{velocity_m_s(m):g} | {per_1000:.1f} | {damping:.1f} | "
              f"{100.0 * m['energy_shares_peak']['removed']:.1f} | {m['failure_mode']} | "
              f"{'yes' if m['quasi_static'] else 'no'} |")
    for diameter, pairs in sorted(by_diameter.items()):
        if len(pairs) < 3:
            continue
        x, y = np.array(pairs).T
        slope, intercept = np.polyfit(x, y, 1)
        print(f"\nD = {diameter:g} mm, {len(pairs)} runs: r = {np.corrcoef(x, y)[0, 1]:.2f}, "
              f"damping share = {slope:.3f} x (per 1000) {intercept:+.2f} %")


if __name__ == "__main__":
    main()
