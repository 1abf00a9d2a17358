"""Solver throughput: particle-steps per second on lattice discs of ~1k, 20k and 170k spheres.

Bonded lattice discs (ctdem.dem.synthetic.lattice_disc, 0.5 mm spheres, rod loading under
velocity control, the default law, damping and energy ledger) are stepped for a fixed
number of steps after a warm-up; the wall time and the process CPU time are reported (on a
shared machine the CPU time is the fairer single-thread figure), median of --repeat runs,
with 1 and 2 threads (the parallel kernels for 2 threads, the serial ones for 1).  A
scene with rigid clusters is timed beside the plain one to show what clusters cost.
Each case runs in its own process, as ``ctdem simulate`` runs one specimen per process: a
parallel run on a small scene leaves the OpenMP pool in a state that slowed the cases timed
after it in the same process by up to 5x on this VM.

    python benchmarks/solver_throughput.py [--sizes 1k 20k 170k] [--repeat 3] [--json FILE]
        [--threads 1 2] [--no-clusters]

Old against new code: copy the old ``src/ctdem`` to OLD/ctdem and alternate
``PYTHONPATH=OLD python benchmarks/solver_throughput.py --sizes 20k --threads 1 --no-clusters``
with the same command without PYTHONPATH (the machine is noisy: several pairs, medians).
"""

import argparse
import json
import statistics
import subprocess
import sys
import time

import numba

from ctdem.config import validate_config
from ctdem.dem.driver import prepare
from ctdem.dem.scene import materials_from_config
from ctdem.dem.synthetic import lattice_disc

SIZES = {"1k": (0.035, 1000), "20k": (0.15, 300), "170k": (0.44, 40)}  # D (m), steps


def bench(D, steps, threads, repeat, clusters=0):
    numba.set_num_threads(threads)
    cfg = validate_config({"dem": {"control": "velocity",
                                   "parallel_min_particles": 0 if threads > 1 else 10 ** 9}})
    scene = lattice_disc(D, 0.5e-3, materials_from_config(cfg["material"]), jitter=0.02,
                         clusters=clusters)
    state = prepare(scene, cfg)
    state.run(20)
    walls, cpus = [], []
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        state.run(steps)
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
    wall = statistics.median(walls)
    cpu = statistics.median(cpus)
    return {"particles": scene.n, "clusters": scene.n_clusters, "threads": threads,
            "steps": steps, "wall_s": wall, "cpu_s": cpu,
            "psteps_per_s_wall": scene.n * steps / wall,
            "psteps_per_s_cpu": scene.n * steps / cpu}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", nargs="+", default=list(SIZES))
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json", default=None)
    parser.add_argument("--threads", nargs="+", type=int, default=[1, 2])
    parser.add_argument("--no-clusters", action="store_true",
                        help="skip the 20k scene with rigid clusters")
    parser.add_argument("--case", nargs=3, metavar=("SIZE", "THREADS", "CLUSTERS"),
                        help=argparse.SUPPRESS)  # one case, in this process
    args = parser.parse_args()
    if args.case:
        size, threads, clusters = args.case[0], int(args.case[1]), int(args.case[2])
        D, steps = SIZES[size]
        row = bench(D, steps, threads, args.repeat, clusters=clusters)
        row["size"] = size + ("+clusters" if clusters else "")
        print(json.dumps(row), flush=True)
        return
    cases = []
    for size in args.sizes:
        cases += [(size, threads, 0) for threads in args.threads
                  if threads <= numba.config.NUMBA_NUM_THREADS]
        if size == "20k" and not args.no_clusters:
            cases.append((size, 1, 60))
    rows = []
    for size, threads, clusters in cases:
        done = subprocess.run([sys.executable, __file__, "--repeat", str(args.repeat), "--case",
                               size, str(threads), str(clusters)],
                              capture_output=True, text=True, check=True)
        rows.append(json.loads(done.stdout.strip().splitlines()[-1]))
        print(json.dumps(rows[-1]), flush=True)
    if args.json:
        with open(args.json, "w") as handle:
            json.dump(rows, handle, indent=1)
    print("| size | particles | clusters | threads | steps | wall s | Mpsteps/s (wall) | "
          "Mpsteps/s (CPU) |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['size']} | {r['particles']} | {r['clusters']} | {r['threads']} | {r['steps']} "
              f"| {r['wall_s']:.2f} | {r['psteps_per_s_wall'] / 1e6:.2f} | "
              f"{r['psteps_per_s_cpu'] / 1e6:.2f} |")


if __name__ == "__main__":
    main()
