"""Speed of ``ctdem export`` on a synthetic snapshot of about 170k particles (issue 16: < 10 s).

Usage: python benchmarks/export_speed.py [--particles 170000] [--repeat 3] [--keep DIR]

Builds a synthetic sim.h5 with the test helper ``tests/simfactory.make_sim`` (a jittered
hexagonal lattice disc of D = 150 mm with its bonds, contacts and four snapshots; the lattice
radius is chosen for the requested particle count), then times ``ctdem.export.run`` end to end
(reading sim.h5, building the sets, writing the .vtu, .pvd and export.json, atomically) on two
files: the one-snapshot file (only the peak kept) and the four-snapshot file. Prints the
particle, bond and contact counts, the median and each wall time of ``--repeat`` runs, and the
folder's size. The machine may be shared: CPU time is printed beside the wall time.
"""

from __future__ import annotations

import argparse
import math
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

import h5py

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from ctdem.config import defaults  # noqa: E402
from ctdem.export import run  # noqa: E402
from simfactory import make_sim  # noqa: E402

D_MM = 150.0


def _one_snapshot(path: Path, out: Path) -> Path:
    shutil.copy(path, out)
    with h5py.File(out, "a") as h5:
        for state in [s for s in h5["snapshots"] if s != "peak"]:
            del h5["snapshots"][state]
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--particles", type=int, default=170_000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--keep", default=None, metavar="DIR",
                        help="keep the sim files and exports in DIR (default: a temporary one)")
    args = parser.parse_args(argv)
    root = Path(args.keep or tempfile.mkdtemp(prefix="export_speed_"))
    root.mkdir(parents=True, exist_ok=True)
    # hexagonal lattice: N = pi D^2 / (8 sqrt(3) r^2) inside the disc
    r_mm = D_MM * math.sqrt(math.pi / (8.0 * math.sqrt(3.0) * args.particles))
    start = time.perf_counter()
    made = make_sim(root / "sim.h5", D_mm=D_MM, r_mm=r_mm)
    print(f"synthetic sim.h5: {made['particles']} particles (+2 loaders), {made['bonds']} "
          f"bonds, built in {time.perf_counter() - start:.1f} s")
    with h5py.File(root / "sim.h5") as h5:
        contacts = h5["snapshots/peak/fn"].shape[0]
    print(f"contacts at the peak: {contacts}")
    config = defaults()
    files = {"1 snapshot (peak)": _one_snapshot(root / "sim.h5", root / "sim_peak.h5"),
             "4 snapshots": root / "sim.h5"}
    print("file               wall_s(median)  runs_wall_s          cpu_s(median)  folder_MB")
    for label, sim in files.items():
        walls, cpus = [], []
        out = root / f"vtk_{sim.stem}"
        for _ in range(args.repeat):
            wall, cpu = time.perf_counter(), time.process_time()
            run(sim, out, config)
            walls.append(time.perf_counter() - wall)
            cpus.append(time.process_time() - cpu)
        size_mb = sum(p.stat().st_size for p in out.iterdir()) / 1e6
        print(f"{label:<18} {statistics.median(walls):>14.2f}  "
              f"{' '.join(f'{w:.2f}' for w in walls):<20} {statistics.median(cpus):>13.2f}  "
              f"{size_mb:>9.1f}")
    if args.keep is None:
        shutil.rmtree(root)


if __name__ == "__main__":
    main()
