"""Where a Brazilian disc's fracture energy lies, against the 4 mm band of absorbed / released.

The paper splits the internal energy into a fractured band 4 mm wide (absorbed) and the rest
(released), and finds "the energy of removed contacts negligible beyond the main fractured
region" (Sect. 6.4).  For each sim.h5 this prints, at its last sample: the absorbed / released
ratio of metrics.json; the damping and removed-bond energy of the band and of the rest as
shares of the external work W (``/series/energy_band``, ``/series/energy_rest``); P at the end
over P_max; and how the energy of the bonds broken in tension spreads about the crack.  A bond
that breaks in tension at its capacity F_t holds F_t^2 / (2 kn) of normal elastic energy
(the tangential part at the break is not in the file, so this is a lower bound per bond, used
only for shares).  The crack's path is the median x of the bonds broken in tension in each
row of y 2.5 mm high (within D/4 of the loaded diameter), so it follows a crack that winds
or turns; shares are those of the bonds whose initial midpoint lies within 2, 5 and 10 mm of
it in x, and within 0.2 R of the poles (the loader zones).

    python benchmarks/fracture_spread.py results/paper/ct/D*/sim.h5
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from ctdem.codes import BREAK_TENSION
from ctdem.formats.sim import load_sim

HALF_WIDTHS_MM = (2.0, 5.0, 10.0)
ROW_M = 2.5e-3  # height of the rows of the crack's path


def crack_path(broken_x, broken_y, y, radius, row=ROW_M):
    """x of the crack's path at each y: the median x of the broken bonds within R/2 of the
    loaded diameter in the row of ``y`` (rows ``row`` high; a row with none takes the
    nearest row's)."""
    near = np.abs(broken_x) < 0.5 * radius
    edges = np.arange(-radius, radius + row, row)
    rows = np.clip(np.digitize(broken_y[near], edges) - 1, 0, edges.size - 2)
    filled = np.unique(rows)
    medians = np.array([np.median(broken_x[near][rows == k]) for k in filled])
    wanted = np.clip(np.digitize(y, edges) - 1, 0, edges.size - 2)
    return medians[np.abs(wanted[:, None] - filled[None, :]).argmin(axis=1)]


def spread(sim_path):
    """One disc's row (see the module's docstring)."""
    sim_path = Path(sim_path)
    sim = load_sim(sim_path)
    metrics = json.loads(sim_path.with_name("metrics.json").read_text())
    x0, y0, b = sim.particles["x0"], sim.particles["y0"], sim.bonds
    work, p = float(sim.energy["W"][-1]), sim.series["P"]
    ledger = {region: {"damping": float(terms["damping"][-1]) / work,
                       "removed": float(terms["removed_tensile"][-1]
                                        + terms["removed_shear"][-1]) / work}
              for region, terms in (("band", sim.energy_band), ("rest", sim.energy_rest))}
    mx, my = 0.5 * (x0[b["i"]] + x0[b["j"]]), 0.5 * (y0[b["i"]] + y0[b["j"]])
    tension = (b["break_step"] >= 0) & (b["break_mode"] == BREAK_TENSION)
    energy = np.where(tension, b["tensile_strength"] ** 2 / (2.0 * b["kn"]), 0.0)
    radius = 0.5 * sim.diameter_m
    distance = np.abs(mx - crack_path(mx[tension], my[tension], my, radius))
    total = float(energy.sum())
    return {"disc": sim_path.parent.name, "D_mm": metrics["D_mm"],
            "failure_mode": metrics["failure_mode"],
            "P_end_over_P_max": float(p[-1] / p.max()),
            "ratio_end": metrics["energy_absorbed_released_end"]["ratio"],
            "damping_band": ledger["band"]["damping"], "damping_rest": ledger["rest"]["damping"],
            "removed_band": ledger["band"]["removed"], "removed_rest": ledger["rest"]["removed"],
            "tension_breaks": int(tension.sum()),
            **{f"within_{w:g}_mm": float(energy[distance < w / 1e3].sum() / total)
               for w in HALF_WIDTHS_MM},
            "loader_zones": float(energy[np.abs(my) > 0.8 * radius].sum() / total)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sims", nargs="+", type=Path)
    parser.add_argument("--json", type=Path, help="write the rows here")
    args = parser.parse_args(argv)
    rows = [spread(p) for p in args.sims]
    print("| disc | mode | P_end / P_max | absorbed / released, end | damping band / rest "
          "[% W] | removed band / rest [% W] | tension breaks | within 2 / 5 / 10 mm of the "
          "crack | loader zones |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['disc']} | {r['failure_mode']} | {r['P_end_over_P_max']:.2f} "
              f"| {r['ratio_end']:.2f} | {100 * r['damping_band']:.1f} / "
              f"{100 * r['damping_rest']:.1f} | {100 * r['removed_band']:.1f} / "
              f"{100 * r['removed_rest']:.1f} | {r['tension_breaks']} "
              f"| {r['within_2_mm']:.2f} / {r['within_5_mm']:.2f} / {r['within_10_mm']:.2f} "
              f"| {r['loader_zones']:.2f} |")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
