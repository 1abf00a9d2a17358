"""Speed and sphere counts of the random mesostructure packing (paper Sect. 8).

Usage: python benchmarks/pack_speed.py [--config config/paper.yaml] [--repeat 3] D_mm ...

Prints one line per diameter: spheres, the paper's count, the relative difference, the
median wall time of the packing (Numba compile excluded: a tiny packing warms it first),
spheres per second, coordination and the largest grading class error.
"""

from __future__ import annotations

import argparse
import statistics
import time

from ctdem.config import load_config
from ctdem.pack import pack_random, packing_report
from ctdem.grading import parse_grading
from ctdem.pack import random_domain
import numpy as np

PAPER_COUNTS = {74: 10_000, 100: 19_000, 150: 46_000, 290: 173_000}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("diameters_mm", type=float, nargs="+")
    parser.add_argument("--config", default="config/paper.yaml")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    cfg = load_config(args.config)
    pack_random(10e-3, cfg["pack"])  # compile / load the kernels
    grading = parse_grading(cfg["pack"]["random"]["grading"], args.config, "grading")
    print("D_mm  spheres  paper  diff_%  wall_s(median)  spheres_per_s  coordination  "
          "grading_err_%")
    for d_mm in args.diameters_mm:
        walls = []
        for _ in range(args.repeat):
            start = time.perf_counter()
            asm = pack_random(d_mm * 1e-3, cfg["pack"])
            walls.append(time.perf_counter() - start)
        wall = statistics.median(walls)
        rep = packing_report(asm, grading, None, np.pi * (d_mm * 1e-3) ** 2 / 4)
        paper = PAPER_COUNTS.get(int(round(d_mm)))
        diff = f"{100 * (asm.n / paper - 1):+.1f}" if paper else "-"
        print(f"{d_mm:5.0f} {asm.n:8d} {paper or '-':>6} {diff:>7} {wall:14.2f} "
              f"{asm.n / wall:14.0f} {rep['coordination']:12.2f} "
              f"{100 * rep['grading_error_max']:12.1f}", flush=True)


if __name__ == "__main__":
    main()
