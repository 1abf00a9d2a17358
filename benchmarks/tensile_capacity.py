"""The largest tensile force at the peak against the capacity of the bond that carries it.

For each sim.h5 with a peak snapshot: the specimen contact with the largest tensile normal
force (the loading bodies' contacts left out, as ``ctdem.analysis.contacts.strong_forces``
does), the smaller radius of its two spheres, their phases, its bond's tensile capacity
(``/bonds/tensile_strength``, N) and the force over it; and how many intact bonds carry at
least 90 % of their capacity then.  One Markdown row per run (BENCHMARKS.md, "the largest
tensile force at the peak").

    python benchmarks/tensile_capacity.py results/paper/ct/D*/sim.h5
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from ctdem.codes import PHASE_LOAD, PHASE_NAMES
from ctdem.formats.sim import load_sim


def capacity_row(path: Path) -> str:
    sim = load_sim(path)
    shot = sim.snapshots.get("peak")
    if shot is None:
        return f"| {path.parent.name} | no peak snapshot | | | | |"
    fn = np.asarray(shot.data["fn"], dtype=float)
    ci, cj = np.asarray(shot.data["contact_i"]), np.asarray(shot.data["contact_j"])
    phase, r = np.asarray(sim.particles["phase"]), np.asarray(sim.particles["r"])
    keep = (phase[ci] != PHASE_LOAD) & (phase[cj] != PHASE_LOAD)
    fn, ci, cj = fn[keep], ci[keep], cj[keep]
    bonds = sim.bonds
    step_peak = int(shot.attrs["step"])
    intact = (np.asarray(bonds["break_step"]) < 0) | (np.asarray(bonds["break_step"]) > step_peak)
    capacity = {(int(a), int(b)): float(t) for a, b, t, ok in
                zip(bonds["i"], bonds["j"], bonds["tensile_strength"], intact) if ok}
    k = int(np.argmin(fn))
    pair = (int(min(ci[k], cj[k])), int(max(ci[k], cj[k])))
    cap = capacity.get(pair, np.nan)
    near = sum(1 for a, b, f in zip(ci, cj, fn)
               if f < 0 and -f >= 0.9 * capacity.get((int(min(a, b)), int(max(a, b))), np.inf))
    kinds = "-".join(PHASE_NAMES[int(phase[p])] for p in pair)
    return (f"| {path.parent.name} | {-fn[k]:.2f} | {1e3 * min(r[pair[0]], r[pair[1]]):.3f} | "
            f"{kinds} | {cap:.2f} | {-fn[k] / cap:.2f} | {near} |")


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sims", nargs="+", type=Path)
    args = parser.parse_args(argv)
    print("| run | largest tensile force (N) | min radius of its pair (mm) | phases | bond "
          "capacity (N) | force / capacity | intact bonds at >= 0.9 of capacity |")
    print("|---|---|---|---|---|---|---|")
    for path in args.sims:
        print(capacity_row(path))


if __name__ == "__main__":
    main()
