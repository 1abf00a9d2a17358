"""E, f_t and the Brazilian peak against the matrix resolution, the bond tolerance and the
bond capacity rule (issue 14).

Each SAMPLE folder is one resolution of the same slice, made by the workflow (its assembly.h5
and specimen_*.h5):

    snakemake --configfile config/paper.yaml --config samples=config/paper/resolution.tsv \
        results_dir=results/resolution -j2      # (the specimen files are enough)
    PYTHONPATH=src python benchmarks/resolution_study.py results/resolution/ct-dmin0.35 \
        results/resolution/ct-dmin0.10 results/resolution/ct-dmin0.5 \
        results/resolution/ct-dmin0.7 [--config config/paper.yaml] [--length-mm 1.0] \
        [--tolerances 1.0 1.05 1.1 1.2] [--jobs 2] [--out results/resolution/study]

Every folder runs under both bond capacity rules (material.bond_capacity radius_squared, the
paper's T min(R)^2, and radius_length, T min(R) L) at the specimens' own bond tolerance; the
first folder also at each of ``--tolerances`` under both. A variant is:
- the virtual tension and compression tests of ``ctdem calibrate`` on the rectangle of the
  config's calibrate section cut from the assembly: E and f_t;
- every disc of the folder (specimen_*.h5), simulated and analysed: P_max, the failure mode,
  quasi-static or not.
Every run has L = ``--length-mm``, one fixed length, so that the folders compare (under
radius_squared nothing but the stresses depends on L, so the table also gives sigma_max at the
assembly's own L, ctdem's default convention, the mean diameter of the free spheres; under
radius_length the capacities depend on L as well, and that column is nan). One
line per variant, a markdown table at the end, one CSV row per run in OUT/runs.csv; a run whose
metrics.json exists is read, not rerun.
"""

import argparse
import csv
import dataclasses
import json
import math
import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numba

from ctdem.config import load_config

CAPACITIES = ("radius_squared", "radius_length")


def _config(path, capacity, tolerance):
    return load_config(path, {"material": {"bond_capacity": capacity,
                                           "bond_tolerance": tolerance}})


def rectangle_run(task):
    """E, f_t, f_c of the calibrate rectangle of one variant (a dict of the result)."""
    from ctdem.calibrate import respond, specimen_rectangle

    folder, config_path, capacity, tolerance, length_m = task
    config = _config(config_path, capacity, tolerance)
    rect = specimen_rectangle(config, folder / "assembly.h5")
    own_length_m = rect.scene.thickness_m
    rect = dataclasses.replace(rect, scene=dataclasses.replace(rect.scene, thickness_m=length_m))
    start = time.perf_counter()
    res = respond(rect, config, steps_to_peak=config["calibrate"]["steps_to_peak"])
    return {"kind": "rectangle", "particles": res["particles"], "E_GPa": res["E_Pa"] / 1e9,
            "E_over_Ec": res["E_Pa"] / (1e9 * config["material"]["matrix_E_GPa"]),
            "f_t_MPa": res["f_t_Pa"] / 1e6, "f_c_MPa": res["f_c_Pa"] / 1e6,
            "own_length_mm": 1e3 * own_length_m, "wall_s": time.perf_counter() - start}


def disc_run(task):
    """Simulate and analyse one disc of one variant at L = length_m (its metrics, in short)."""
    import ctdem.analysis
    from ctdem.dem.driver import run_scene
    from ctdem.dem.scene import load_specimen

    specimen, config_path, capacity, tolerance, length_m, run_dir = task
    config = _config(config_path, capacity, tolerance)
    metrics_path = run_dir / "metrics.json"
    if not metrics_path.exists():
        run_dir.mkdir(parents=True, exist_ok=True)
        scene = load_specimen(specimen, config["material"])
        own = scene.thickness_m
        scene = dataclasses.replace(scene, thickness_m=length_m)
        numba.set_num_threads(1)
        run_scene(scene, config, run_dir / "sim.h5", inputs=[specimen], progress=False)
        metrics = ctdem.analysis.run(run_dir / "sim.h5", metrics_path, config)
        (run_dir / "own_length.json").write_text(json.dumps({"own_length_m": own}))
    metrics = json.loads(metrics_path.read_text())
    own = json.loads((run_dir / "own_length.json").read_text())["own_length_m"]
    return {"kind": "disc", "specimen": specimen.stem, "particles": metrics.get("particles"),
            "P_max_N": metrics["P_max_N"], "sigma_max_MPa": metrics["sigma_max_MPa"],
            "sigma_own_L_MPa": (metrics["sigma_max_MPa"] * length_m / own
                                if capacity == "radius_squared" else math.nan),
            "own_length_mm": 1e3 * own, "failure_mode": metrics["failure_mode"],
            "quasi_static": metrics.get("quasi_static"), "wall_s": metrics.get("wall_s")}


def _variants(folders, tolerances):
    for k, folder in enumerate(folders):
        for capacity in CAPACITIES:
            yield folder, capacity, None
            if k == 0:
                for tolerance in tolerances:
                    yield folder, capacity, tolerance


def _summary(folder, capacity, tolerance, rect, discs):
    p = [d["P_max_N"] for d in discs]
    s = [d["sigma_max_MPa"] for d in discs]
    own = [d["sigma_own_L_MPa"] for d in discs]
    return {"sample": folder.name, "capacity": capacity,
            "tolerance": "specimen's" if tolerance is None else f"{tolerance:g}",
            "disc_particles": discs[0]["particles"], "own_length_mm": rect["own_length_mm"],
            "E_GPa": rect["E_GPa"], "E_over_Ec": rect["E_over_Ec"], "f_t_MPa": rect["f_t_MPa"],
            "f_c_MPa": rect["f_c_MPa"], "P_max_mean_N": statistics.mean(p),
            "P_max_range_N": f"{min(p):.1f}-{max(p):.1f}",
            "sigma_mean_MPa": statistics.mean(s), "sigma_own_L_mean_MPa": statistics.mean(own),
            "central": sum(d["failure_mode"] == "central_split" for d in discs),
            "quasi_static": sum(bool(d["quasi_static"]) for d in discs), "n": len(discs)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path)
    parser.add_argument("--config", type=Path, default=Path("config/paper.yaml"))
    parser.add_argument("--length-mm", type=float, default=1.0)
    parser.add_argument("--tolerances", nargs="*", type=float, default=[1.0, 1.05, 1.1, 1.2])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=Path("results/resolution/study"))
    args = parser.parse_args()
    length_m = 1e-3 * args.length_mm
    variants = list(_variants(args.folders, args.tolerances))
    with ProcessPoolExecutor(args.jobs) as pool:
        rect_jobs, disc_jobs = {}, {}
        for folder, capacity, tolerance in variants:
            key = (folder, capacity, tolerance)
            rect_jobs[key] = pool.submit(rectangle_run, (folder, args.config, capacity,
                                                         tolerance, length_m))
            name = f"{capacity}_tol{'-' if tolerance is None else f'{tolerance:g}'}"
            disc_jobs[key] = [pool.submit(disc_run, (spec, args.config, capacity, tolerance,
                                                     length_m,
                                                     args.out / folder.name / name / spec.stem))
                              for spec in sorted(folder.glob("specimen_*.h5"))]
        rows, summaries = [], []
        for key in rect_jobs:
            rect = rect_jobs[key].result()
            discs = [job.result() for job in disc_jobs[key]]
            base = {"sample": key[0].name, "capacity": key[1],
                    "tolerance": "" if key[2] is None else key[2], "length_mm": args.length_mm}
            rows += [{**base, **rect}] + [{**base, **d} for d in discs]
            summaries.append(_summary(*key, rect, discs))
            m = summaries[-1]
            print(f"{m['sample']} {m['capacity']} tolerance {m['tolerance']}: E {m['E_GPa']:.2f} "
                  f"GPa, f_t {m['f_t_MPa']:.2f} MPa, P_max {m['P_max_mean_N']:.1f} N "
                  f"({m['P_max_range_N']}), sigma {m['sigma_mean_MPa']:.2f} MPa at L "
                  f"{args.length_mm:g} mm, {m['central']}/{m['n']} central", flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    fields = sorted({k for r in rows for k in r})
    with open(args.out / "runs.csv", "w", newline="") as fh:
        writer = csv.DictWriter(fh, fields)
        writer.writeheader()
        writer.writerows(rows)
    print(f"\nL = {args.length_mm:g} mm for every stress but the one at the assembly's own L "
          f"(runs: {args.out / 'runs.csv'})\n")
    print("| sample | capacity | bond tolerance | disc particles | own L (mm) | E (GPa) | E / E_c "
          "| f_t (MPa) | f_c (MPa) | P_max mean (range) [N] | sigma_max (MPa) | sigma_max at own L "
          "(MPa) | central | quasi-static |")
    print("|" + "---|" * 14)
    for m in summaries:
        print(f"| {m['sample']} | {m['capacity']} | {m['tolerance']} | {m['disc_particles']} | "
              f"{m['own_length_mm']:.3f} | {m['E_GPa']:.2f} | {m['E_over_Ec']:.3f} | "
              f"{m['f_t_MPa']:.2f} | {m['f_c_MPa']:.1f} | {m['P_max_mean_N']:.1f} "
              f"({m['P_max_range_N']}) | {m['sigma_mean_MPa']:.2f} | "
              f"{m['sigma_own_L_mean_MPa']:.2f} | {m['central']} of {m['n']} | "
              f"{m['quasi_static']} of {m['n']} |")


if __name__ == "__main__":
    main()
