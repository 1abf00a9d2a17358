"""Solver throughput: particle-steps per second on lattice discs of ~1k to 170k spheres.

Bonded lattice discs (ctdem.dem.synthetic.lattice_disc, 0.5 mm spheres, rod loading under
velocity control, the default law, damping and energy ledger) are stepped for a fixed
number of steps after a warm-up; the wall time and the process CPU time are reported (on a
shared machine the CPU time is the fairer single-thread figure), median of --repeat runs,
with 1 and 2 threads.  One thread runs the serial kernels; more threads run what
``ctdem simulate`` would (``--kernels auto``: from ``dem.parallel_min_particles`` up the
parallel kernels while they are the faster, ``ctdem.dem.state.KernelChoice``; the serial ones
below) or the parallel kernels whatever the size and the speed (``--kernels parallel``: where
the threshold comes from).  The ``kernels`` column says which ran (with ``auto``, the
share of the timed steps the parallel kernel ran, after a warm-up past the choice's first
trial, as in any run longer than a few seconds).  A scene with rigid clusters
is timed beside the plain 20k one to show what clusters cost.  Each case runs in its own
process, as ``ctdem simulate`` runs one specimen per process: a parallel run on a small scene
leaves the OpenMP pool in a state that slowed the cases timed after it in the same process by
up to 5x on this VM.

    python benchmarks/solver_throughput.py [--sizes 1k 20k 170k] [--repeat 3] [--json FILE]
        [--threads 1 2] [--kernels auto|parallel] [--no-clusters]
        [--against OLD_SRC --pairs 3]

Old against new code (``--against``): the folder holding the old ``ctdem`` package (say a
copy of the old ``src``); each case runs ``--pairs`` times with each code, in alternating
processes (the old code first in odd pairs, the new first in even ones), and the table gives
both medians and the median (range) of the pairs' new/old ratios, with the load average seen
before each process (the machine is shared and noisy).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numba

import ctdem
from ctdem.config import validate_config
from ctdem.dem.driver import prepare
from ctdem.dem.layout import PRM_PARALLEL
from ctdem.dem.scene import materials_from_config
from ctdem.dem.synthetic import lattice_disc

try:
    from ctdem.dem.state import FIRST_TRIAL_S
except ImportError:  # code from before the kernel choice (--against)
    FIRST_TRIAL_S = 0.0

#: size -> (disc diameter in m, timed steps per run: about 1-7 million particle-steps)
SIZES = {"1k": (0.035, 1000), "2k": (0.05, 500), "5k": (0.075, 300), "10k": (0.106, 200),
         "20k": (0.15, 300), "170k": (0.44, 40)}


def bench(D, steps, threads, repeat, clusters=0, kernels="auto"):
    numba.set_num_threads(threads)
    dem = {"control": "velocity"}
    if threads == 1:
        dem["parallel_min_particles"] = 10 ** 9
    elif kernels == "parallel":
        dem["parallel_min_particles"] = 0
    cfg = validate_config({"dem": dem})
    scene = lattice_disc(D, 0.5e-3, materials_from_config(cfg["material"]), jitter=0.02,
                         clusters=clusters)
    state = prepare(scene, cfg)
    choice = getattr(state, "kernel_choice", None)  # None: code from before the choice
    if choice is not None and kernels == "parallel":
        choice.mode = "parallel"
    warm = time.perf_counter()
    state.run(20)
    if choice is not None and choice.mode == "auto" and state.prm[PRM_PARALLEL]:
        # past the choice's first trial, as in any run longer than a few seconds
        while time.perf_counter() - warm < 1.5 * FIRST_TRIAL_S:
            state.run(steps)
    before = dict(choice.steps) if choice is not None else None
    walls, cpus = [], []
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        state.run(steps)
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
    wall = statistics.median(walls)
    cpu = statistics.median(cpus)
    used = "parallel" if state.prm[PRM_PARALLEL] else "serial"
    if choice is not None and used == "parallel" and choice.mode == "auto":
        par = choice.steps[True] - before[True]
        used = f"auto ({100 * par / (par + choice.steps[False] - before[False]):.0f} % parallel)"
    return {"particles": scene.n, "clusters": scene.n_clusters, "threads": threads,
            "kernels": used,
            "steps": steps, "wall_s": wall, "cpu_s": cpu,
            "psteps_per_s_wall": scene.n * steps / wall,
            "psteps_per_s_cpu": scene.n * steps / cpu}


def run_case(case, repeat, kernels, src=None):
    """One case in a fresh process (``src``: the folder of the ``ctdem`` to time)."""
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = str(src)
    load = os.getloadavg()[0]
    done = subprocess.run([sys.executable, __file__, "--repeat", str(repeat), "--kernels",
                           kernels, "--case", *map(str, case)],
                          capture_output=True, text=True, check=True, env=env)
    row = json.loads(done.stdout.strip().splitlines()[-1])
    row["load"] = load
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", nargs="+", default=["1k", "20k", "170k"], choices=SIZES)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json", default=None)
    parser.add_argument("--threads", nargs="+", type=int, default=[1, 2])
    parser.add_argument("--kernels", choices=("auto", "parallel"), default="auto",
                        help="with more than one thread: ctdem simulate's choice, or parallel")
    parser.add_argument("--no-clusters", action="store_true",
                        help="skip the 20k scene with rigid clusters")
    parser.add_argument("--against", type=Path, default=None,
                        help="folder holding the old ctdem package: paired old/new runs")
    parser.add_argument("--pairs", type=int, default=3)
    parser.add_argument("--case", nargs=3, metavar=("SIZE", "THREADS", "CLUSTERS"),
                        help=argparse.SUPPRESS)  # one case, in this process
    args = parser.parse_args()
    if args.case:
        size, threads, clusters = args.case[0], int(args.case[1]), int(args.case[2])
        D, steps = SIZES[size]
        row = bench(D, steps, threads, args.repeat, clusters=clusters, kernels=args.kernels)
        row["size"] = size + ("+clusters" if clusters else "")
        print(json.dumps(row), flush=True)
        return
    cases = []
    for size in args.sizes:
        cases += [(size, threads, 0) for threads in args.threads
                  if threads <= numba.config.NUMBA_NUM_THREADS]
        if size == "20k" and not args.no_clusters:
            cases.append((size, 1, 60))
    if args.against is not None:
        return paired(cases, args)
    rows = []
    for case in cases:
        rows.append(run_case(case, args.repeat, args.kernels))
        print(json.dumps(rows[-1]), flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    print("| size | particles | clusters | threads | kernels | steps | wall s | Mpsteps/s (wall) "
          "| Mpsteps/s (CPU) | load |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['size']} | {r['particles']} | {r['clusters']} | {r['threads']} | "
              f"{r['kernels']} | {r['steps']} | {r['wall_s']:.2f} | "
              f"{r['psteps_per_s_wall'] / 1e6:.2f} | {r['psteps_per_s_cpu'] / 1e6:.2f} | "
              f"{r['load']:.1f} |")


def paired(cases, args):
    """Old and new code on each case in alternating processes; medians and pair ratios."""
    new_src = Path(ctdem.__file__).resolve().parents[1]
    rows = []
    for case in cases:
        pairs = []
        for p in range(args.pairs):
            order = ("old", "new") if p % 2 == 0 else ("new", "old")
            got = {which: run_case(case, args.repeat, args.kernels,
                                   args.against if which == "old" else new_src)
                   for which in order}
            pairs.append(got)
            print(json.dumps(got), flush=True)
        rows.append((case, pairs))
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    print("| size | threads | kernels (old / new) | old Mpsteps/s (wall / CPU) | "
          "new Mpsteps/s (wall / CPU) | new/old wall, median (range) | new/old CPU | load |")
    print("|---|---|---|---|---|---|---|---|")
    for case, pairs in rows:
        def med(which, key):
            return statistics.median(p[which][key] for p in pairs) / 1e6
        ratio = {key: sorted(p["new"][key] / p["old"][key] for p in pairs)
                 for key in ("psteps_per_s_wall", "psteps_per_s_cpu")}
        loads = [p[w]["load"] for p in pairs for w in p]
        size = case[0] + ("+clusters" if case[2] else "")
        rw, rc = ratio["psteps_per_s_wall"], ratio["psteps_per_s_cpu"]
        print(f"| {size} | {case[1]} | {pairs[0]['old']['kernels']} / "
              f"{pairs[0]['new']['kernels']} | {med('old', 'psteps_per_s_wall'):.2f} / "
              f"{med('old', 'psteps_per_s_cpu'):.2f} | {med('new', 'psteps_per_s_wall'):.2f} / "
              f"{med('new', 'psteps_per_s_cpu'):.2f} | {statistics.median(rw):.2f} "
              f"({rw[0]:.2f}-{rw[-1]:.2f}) | {statistics.median(rc):.2f} | "
              f"{min(loads):.1f}-{max(loads):.1f} |")


if __name__ == "__main__":
    main()
