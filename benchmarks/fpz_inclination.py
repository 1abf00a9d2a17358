"""How much of the FPZ width is the crack's inclination across the mid-height strip.

A vertical ramp fitted to ux over the mid-height strip (``analysis.fpz_strip_mm`` high) sees
a sharp crack that crosses the strip at an angle as a zone as wide as the horizontal distance
the crack travels across the strip.  For each sim.h5, at the FPZ state, this script sets side
by side: the vertical ramp (``ctdem.analysis.fpz.fpz_from_jump``); the inclination of the
broken bonds in the strip (``crack_slope``) and the zone the analysis keeps
(``zone_fit``: vertical, or along the bonds where that explains more); and, the alternative not taken, the ramp inclined at whatever angle explains ux best,
searched every 2.5 degrees up to 35 degrees with no regard to the bonds.
Prints one row per disc; ``--json`` writes them.

    python benchmarks/fpz_inclination.py results/mortar/D*/sim.h5
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from ctdem.analysis import fpz
from ctdem.analysis.metrics import Context
from ctdem.config import defaults
from ctdem.formats.sim import load_sim

SLOPES = np.tan(np.radians(np.arange(-35.0, 35.1, 2.5)))  # theta -35 to 35 deg


def inclined_fit(x0, y0, ux, diameter_m, options, slopes=SLOPES):
    """The ramp fit of :func:`ctdem.analysis.fpz.fpz_from_jump` (with the analysis
    ``options``) for each slope ``s``; the fit with the largest explained share and its slope."""
    best = None
    for s in slopes:
        fit = fpz.fpz_from_jump(x0, y0, ux, diameter_m, strip_m=options["fpz_strip_mm"] / 1e3,
                                bin_m=options["fpz_bin_mm"] / 1e3, slope=s)
        explained = fit["explained"] if math.isfinite(fit["explained"]) else -math.inf
        if best is None or explained > best[1]["explained"]:
            best = (float(s), dict(fit, explained=explained))
    return best


def disc_row(path, state):
    """One disc's vertical, kept (the analysis' own, ``Context.jump_at``) and ux-only zones
    at ``state``, with the default analysis options."""
    sim, options = load_sim(path), defaults()["analysis"]
    context = Context(sim, options)
    mask, d = sim.specimen_mask, sim.diameter_m
    x0, y0 = sim.particles["x0"][mask], sim.particles["y0"][mask]
    ux = sim.snapshots[state].data["ux"][mask]
    _, vertical = inclined_fit(x0, y0, ux, d, options, slopes=(0.0,))
    kept = context.jump_at(state)
    slope, ux_only = inclined_fit(x0, y0, ux, d, options)
    return {"disc": Path(path).parent.name, "D_mm": d * 1e3, "state": state,
            "vertical_width_mm": vertical["width_m"] * 1e3,
            "vertical_explained": vertical["explained"],
            "bonds_theta_deg": kept["bonds_inclination_deg"],
            "kept_theta_deg": kept["inclination_deg"], "kept_width_mm": kept["width_m"] * 1e3,
            "kept_explained": kept["explained"],
            "ux_only_theta_deg": math.degrees(math.atan(slope)),
            "ux_only_width_mm": ux_only["width_m"] * 1e3,
            "ux_only_explained": ux_only["explained"]}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sims", nargs="+", type=Path)
    parser.add_argument("--state", default="post80", help="snapshot analysed (post80)")
    parser.add_argument("--json", type=Path, help="write the rows here")
    args = parser.parse_args(argv)
    rows = [disc_row(p, args.state) for p in args.sims]
    print("| disc | vertical w [mm] | explained | bonds theta [deg] | kept theta [deg] "
          "| kept w [mm] | explained | ux-only theta [deg] | ux-only w [mm] | explained |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        bonds = "n/a" if r["bonds_theta_deg"] is None else f"{r['bonds_theta_deg']:+.1f}"
        print(f"| {r['disc']} | {r['vertical_width_mm']:.2f} | {r['vertical_explained']:.2f} "
              f"| {bonds} | {r['kept_theta_deg']:+.1f} | {r['kept_width_mm']:.2f} "
              f"| {r['kept_explained']:.2f} | {r['ux_only_theta_deg']:+.1f} "
              f"| {r['ux_only_width_mm']:.2f} | {r['ux_only_explained']:.2f} |")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
