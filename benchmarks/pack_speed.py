"""Speed and sphere counts of the random mesostructure packing (paper Sect. 8).

Usage: python benchmarks/pack_speed.py [--config config/paper.yaml] [--repeat 3] D_mm ...
       python benchmarks/pack_speed.py --phases results/mortar/phases.h5 --tile 1 2 3

The second form packs a phase map tiled N x N times (labels renumbered), a CT-like field of
N times the slice's size, with the default configuration.

Prints one line per diameter: spheres, the paper's count, the relative difference, the
median wall and CPU time of the packing (Numba compile excluded: a tiny packing warms it
first), spheres per second of wall time, coordination and the largest grading class error.
The machine is shared: CPU time is the packing's own share of it.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from ctdem.config import load_config
from ctdem.pack.grading import parse_grading
from ctdem.pack.quality import packing_report
from ctdem.pack.random import pack_random

PAPER_COUNTS = {74: 10_000, 100: 19_000, 150: 46_000, 290: 173_000}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("diameters_mm", type=float, nargs="*")
    parser.add_argument("--config", default="config/paper.yaml")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--phases", default=None, help="phase map to tile (CT-like packing)")
    parser.add_argument("--tile", type=int, nargs="+", default=[1])
    args = parser.parse_args(argv)
    if args.phases:
        return tiled(args.phases, args.tile, args.repeat)
    cfg = load_config(args.config)
    pack_random(10e-3, cfg["pack"])  # compile / load the kernels
    grading = parse_grading(cfg["pack"]["random"]["grading"], args.config, "grading")
    print("D_mm  spheres  paper  diff_%  wall_s(median)  cpu_s(median)  spheres_per_s  "
          "coordination  grading_err_%")
    for d_mm in args.diameters_mm:
        walls, cpus = [], []
        for _ in range(args.repeat):
            start, cpu = time.perf_counter(), time.process_time()
            asm = pack_random(d_mm * 1e-3, cfg["pack"])
            walls.append(time.perf_counter() - start)
            cpus.append(time.process_time() - cpu)
        wall = statistics.median(walls)
        cpu = statistics.median(cpus)
        rep = packing_report(asm, grading, None, np.pi * (d_mm * 1e-3) ** 2 / 4)
        paper = PAPER_COUNTS.get(int(round(d_mm)))
        diff = f"{100 * (asm.n / paper - 1):+.1f}" if paper else "-"
        print(f"{d_mm:5.0f} {asm.n:8d} {paper or '-':>6} {diff:>7} {wall:14.2f} {cpu:14.2f} "
              f"{asm.n / wall:14.0f} {rep['coordination']:12.2f} "
              f"{100 * rep['grading_error_max']:12.1f}", flush=True)


def tile_phase_map(phase, label, n_rows, n_cols):
    """The phase map repeated ``n_rows`` x ``n_cols`` times, grain labels renumbered per tile."""
    big_phase = np.tile(phase, (n_rows, n_cols))
    offsets = (np.arange(n_rows * n_cols) * (int(label.max()) + 1)).reshape(n_rows, n_cols)
    big_label = np.tile(label, (n_rows, n_cols)).astype(np.int64)
    big_label += np.kron(offsets, np.ones(label.shape, np.int64))
    big_label[np.tile(label, (n_rows, n_cols)) == 0] = 0
    return big_phase, big_label.astype(np.int32)


def tiled(path, tiles, repeat):
    """Pack a phase map tiled n x n times; print spheres, times and quality."""
    from ctdem.config import defaults
    from ctdem.formats.phases import read_phases
    from ctdem.pack.phasemap import pack_phase_map, pixel_domain

    phase, label, pixel = read_phases(path)
    cfg = defaults()
    grading = parse_grading(cfg["pack"]["matrix_grading"], "defaults", "g")
    pack_phase_map(phase[:60, :60], label[:60, :60], pixel, cfg["pack"])  # warm the kernels
    print("tile  field_mm  spheres  clusters  wall_s(median)  cpu_s(median)  spheres_per_s  "
          "coordination  grading_err_%")
    for n in tiles:
        big_phase, big_label = tile_phase_map(phase, label, n, n)
        walls, cpus = [], []
        for _ in range(repeat):
            start, cpu = time.perf_counter(), time.process_time()
            asm = pack_phase_map(big_phase, big_label, pixel, cfg["pack"])
            walls.append(time.perf_counter() - start)
            cpus.append(time.process_time() - cpu)
        wall, cpu = statistics.median(walls), statistics.median(cpus)
        rep = packing_report(asm, grading, pixel_domain(big_phase == 1, pixel),
                             np.count_nonzero(big_phase == 1) * pixel**2)
        field = f"{big_phase.shape[1] * pixel * 1e3:.0f}x{big_phase.shape[0] * pixel * 1e3:.0f}"
        print(f"{n:4d} {field:>9} {asm.n:8d} {rep['clusters']:9d} {wall:14.2f} {cpu:14.2f} "
              f"{asm.n / wall:14.0f} {rep['coordination']:12.2f} "
              f"{100 * rep['grading_error_max']:12.1f}", flush=True)


if __name__ == "__main__":
    main()
