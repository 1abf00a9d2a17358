"""sigma_max and v/D at the peak with the bond strengths scaled, against the paper's.

Each specimen runs (``ctdem simulate`` + ``ctdem analyze``, one thread, ``--jobs`` at a time)
with the configuration's tensile and cohesive strengths T and C of the matrix and the ITZ
times each factor f (and, with ``--bond-capacity``, another ``material.bond_capacity``),
nothing else changed, under ``OUT/f<f>/<specimen>/``.  Printed: every
run's P_max, sigma_max, v/D at the peak and failure mode; its bonds' mean capacity ratio
under another radius in ``T R^2`` (:func:`capacity_ratios`); then per diameter and factor the
means over the central splits, each against the paper's number (``report.reference_csv``).

The out-of-plane length L divides sigma_max and leaves v/D unchanged, so a gap in v/D is one
that no choice of L closes; a common strength factor moves both (BENCHMARKS.md ## paper, "one
strength factor against the out-of-plane length").

    python benchmarks/strength_scaling.py results/paper/ct/specimen_D*_s0.h5 \\
        --config config/paper.yaml --factors 1 2.2 --out results/strength_scaling --jobs 2
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import pandas as pd

from ctdem.config import load_config
from ctdem.formats.metrics import load_metrics
from ctdem.formats.reference import read_reference
from ctdem.formats.sim import load_sim
from ctdem.report.reference import DROP, QUANTITIES

#: the material keys a factor scales: the bonds' tensile and cohesive strengths
STRENGTH_KEYS = ("matrix_T_MPa", "matrix_C_MPa", "itz_T_MPa", "itz_C_MPa")


def scaled_config(path, factor, bond_capacity=None) -> dict:
    """The configuration at ``path`` with every bond strength (:data:`STRENGTH_KEYS`) times
    ``factor``, and ``material.bond_capacity`` replaced where given."""
    material = load_config(path)["material"]
    scaled = {k: material[k] * factor for k in STRENGTH_KEYS}
    if bond_capacity:
        scaled["bond_capacity"] = bond_capacity
    return load_config(path, {"material": scaled})


def capacity_ratios(sim_path) -> dict:
    """How much stronger the bonds of a run would be with another radius in ``T R^2``: the
    means over its bonds (all, and those that broke) of ``(R_mean / R_min)^2`` and
    ``(R_max / R_min)^2``, R_mean the two spheres' mean radius."""
    sim = load_sim(sim_path)
    i, j = np.asarray(sim.bonds["i"]), np.asarray(sim.bonds["j"])
    broken = np.asarray(sim.bonds["break_step"]) >= 0
    r = np.asarray(sim.particles["r"])
    low, high = np.minimum(r[i], r[j]), np.maximum(r[i], r[j])
    mean_sq, max_sq = ((low + high) / 2 / low) ** 2, (high / low) ** 2
    return {"bonds": i.size, "broken": int(broken.sum()),
            "mean_all": mean_sq.mean(), "mean_broken": mean_sq[broken].mean(),
            "max_all": max_sq.mean(), "max_broken": max_sq[broken].mean()}


def run_one(specimen, config_path, factor, out, bond_capacity=None) -> Path:
    """Simulate and analyse one specimen at one factor; the metrics.json written."""
    import numba

    import ctdem.analysis
    from ctdem.dem import run

    numba.set_num_threads(1)
    config = scaled_config(config_path, factor, bond_capacity)
    folder = Path(out) / f"f{factor:g}" / Path(specimen).stem.removeprefix("specimen_")
    folder.mkdir(parents=True, exist_ok=True)
    metrics = folder / "metrics.json"
    if not metrics.is_file():
        run(specimen, folder / "sim.h5", config)
        ctdem.analysis.run(folder / "sim.h5", metrics, config)
    return metrics


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("specimens", nargs="+", type=Path)
    parser.add_argument("--config", type=Path, required=True)
    parser.add_argument("--factors", nargs="+", type=float, default=[1.0])
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--bond-capacity", help="material.bond_capacity of every run (default: "
                        "the config's)")
    args = parser.parse_args(argv)
    tasks = [(s, f) for f in args.factors for s in args.specimens]
    with ProcessPoolExecutor(args.jobs) as pool:
        paths = list(pool.map(run_one, [s for s, _ in tasks], [args.config] * len(tasks),
                              [f for _, f in tasks], [args.out] * len(tasks),
                              [args.bond_capacity] * len(tasks)))
    rows = []
    for (specimen, factor), path in zip(tasks, paths):
        m = load_metrics(path)
        rows.append({"run": path.parent.name, "factor": factor, "D_mm": m["D_mm"],
                     "P_max_N": m["P_max_N"], "sigma_max_MPa": m["sigma_max_MPa"],
                     "v_over_D_peak_percent": 100.0 * m["v_over_D_peak"],
                     "failure_mode": m["failure_mode"]})
    frame = pd.DataFrame(rows)
    print("| run | f | P_max (N) | sigma_max (MPa) | v/D at the peak (%) | failure mode |")
    print("|---|---|---|---|---|---|")
    for r in frame.itertuples():
        print(f"| {r.run} | {r.factor:g} | {r.P_max_N:.1f} | {r.sigma_max_MPa:.3f} | "
              f"{r.v_over_D_peak_percent:.4f} | {r.failure_mode} |")
    print("\n| run | f | bonds | broken | mean (R_mean / R_min)^2: all / broken | "
          "mean (R_max / R_min)^2: all / broken |")
    print("|---|---|---|---|---|---|")
    for (specimen, factor), path in zip(tasks, paths):
        c = capacity_ratios(path.with_name("sim.h5"))
        print(f"| {path.parent.name} | {factor:g} | {c['bonds']} | {c['broken']} | "
              f"{c['mean_all']:.2f} / {c['mean_broken']:.2f} | "
              f"{c['max_all']:.2f} / {c['max_broken']:.2f} |")
    reference = load_config(args.config)["report"].get("reference_csv")
    paper = read_reference(reference, QUANTITIES, DROP) if reference else None
    print("\n| D (mm) | f | central splits | sigma_max mean (MPa) | / paper | v/D mean (%) | "
          "/ paper | sigma_max / (v/D) (MPa per %) | / paper |")
    print("|---|---|---|---|---|---|---|---|---|")
    valid = frame[frame.failure_mode == "central_split"]
    for (diameter, factor), g in valid.groupby(["D_mm", "factor"]):
        sigma, strain = g.sigma_max_MPa.mean(), g.v_over_D_peak_percent.mean()
        ref = {}
        if paper is not None:
            at = paper[(paper.D_mm == diameter) & paper.D_to_mm.isna()]
            ref = dict(zip(at.quantity, at.value))
        ps, pv = ref.get("sigma_max_MPa", np.nan), ref.get("v_over_D_peak_percent", np.nan)
        print(f"| {diameter:g} | {factor:g} | {len(g)} | {sigma:.3f} | {sigma / ps:.2f} | "
              f"{strain:.4f} | {strain / pv:.2f} | {sigma / strain:.2f} | "
              f"{(sigma / strain) / (ps / pv):.2f} |")


if __name__ == "__main__":
    main()
