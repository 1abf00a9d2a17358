"""E and nu of an assembly under ctdem calibrate's compression test, and the L for E = 3 E_c.

The paper reports a global E of about 3 E_c and nu 0.21 (paper/DIGEST.md). ctdem's
out-of-plane length L is the mean diameter of the free spheres (ctdem.pack.phasemap.
default_thickness). The stress of a virtual test is P / (W L) and nothing else depends on L
(the masses are those of 3-D spheres), so E is proportional to 1 / L and the L for E = 3 E_c is
L E / (3 E_c); the script checks that by rerunning one rectangle at L / 2.

    PYTHONPATH=src python benchmarks/calibrate_L.py [results/mortar/assembly.h5] [--repeats 3]

Three 12 x 48 mm rectangles (centred at x = 14, 25 and 36 mm of the field, mid-height), the
default material (E_c 15 GPa, ks/kn 0.2), calibrate.steps_to_peak; one line per rectangle and
the medians.
"""

import argparse
import dataclasses
import statistics
import time

from ctdem.calibrate import respond, specimen_rectangle
from ctdem.config import load_config
from ctdem.formats.assembly import read_assembly


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("assembly", nargs="?", default="results/mortar/assembly.h5")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    asm = read_assembly(args.assembly)
    yc = 0.5e3 * (asm.y.min() + asm.y.max())
    e_c = None
    rows = []
    for xc in (14.0, 25.0, 36.0):
        config = load_config(None, {"calibrate": {"center_mm": [xc, yc]}})
        e_c = 1e9 * config["material"]["matrix_E_GPa"]
        rect = specimen_rectangle(config, args.assembly)
        walls = []
        for _ in range(args.repeats):
            start = time.perf_counter()
            res = respond(rect, config, tests=("compression",),
                          steps_to_peak=config["calibrate"]["steps_to_peak"])
            walls.append(time.perf_counter() - start)
        L = res["thickness_m"]
        rows.append((xc, res["particles"], res["E_Pa"], res["nu"], L, statistics.median(walls)))
        print(f"x {xc:4.0f} mm: {res['particles']} particles, E {res['E_Pa'] / 1e9:.3f} GPa "
              f"= {res['E_Pa'] / e_c:.3f} E_c, nu {res['nu']:.3f}, L {1e3 * L:.4f} mm, "
              f"wall {statistics.median(walls):.2f} s (median of {args.repeats})")
    half = dataclasses.replace(rect, scene=dataclasses.replace(rect.scene,
                                                              thickness_m=0.5 * L))
    check = respond(half, config, tests=("compression",),
                    steps_to_peak=config["calibrate"]["steps_to_peak"])
    print(f"L / 2 on the last rectangle: E x {check['E_Pa'] / rows[-1][2]:.6f} (2 expected), "
          f"nu {check['nu']:.3f}")
    e = statistics.median(r[2] for r in rows)
    nu = statistics.median(r[3] for r in rows)
    L = rows[0][4]
    print(f"median E {e / 1e9:.3f} GPa = {e / e_c:.3f} E_c, nu {nu:.3f} at L {1e3 * L:.4f} mm; "
          f"E = 3 E_c needs L = {1e3 * L * e / (3 * e_c):.4f} mm "
          f"({e / (3 * e_c):.3f} x the mean diameter)")


if __name__ == "__main__":
    main()
