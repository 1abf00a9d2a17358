"""Where a Brazilian disc's displacement comes from: the disc's interior, its rim, the loaders.

For each sim.h5, the platen displacement v at two states (``pre80`` on the rising branch and
``peak``) is set against the shortening of the loaded diameter between gauges inside the disc
(the mean ``uy`` of the spheres near the axis at y = +-rho R), and each is turned into the
Young's modulus an elastic disc under the same arc load would need to show it:

    E_rho = sigma_s g / (delta_rho / D),   g = -1/2 int (s_y - nu s_x) drho' between the gauges

with sigma_s = 2 P / (pi D L) and (s_x, s_y) Hondros's axis stresses per unit sigma_s
(``ctdem.analysis.elastic_disc.axis_shortening``), taken between the gauges' mean positions,
for an arc of half-angle asin(b / D), b the width over which the specimen touches the top
loader on the rising branch; rho = 1 is v itself (E_1).  Where E_0.5 of two sizes agree but
E_1 does not, the difference lies in the outer half of the disc and its contact with the
loaders; where E_0.5 differs, it lies in the material.  Also: E_tan, the tangent of P(v)
between 10 and 40 % of P_max turned into E the same way; v/D over sigma_s / E_tan (g(1) for
an elastic disc, and free of the out-of-plane length L, which divides both sigma_s and E);
the bonds broken by each state; the area share of aggregate in the disc (BENCHMARKS.md,
paper, "the strain at the peak against the size").

    python benchmarks/disc_compliance.py results/paper/ct/D*_s0/sim.h5 --nu 0.2
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from ctdem.analysis.elastic_disc import axis_shortening
from ctdem.codes import PHASE_AGGREGATE
from ctdem.formats.sim import load_sim

GAUGES = (0.5, 0.9)  # rho of the interior gauges
#: (state, column) summarised per diameter
SUMMARY = (("peak", "sigma_MPa"), ("peak", "v_over_D_percent"), ("peak", "E_tangent_GPa"),
           ("peak", "E_1_over_E_tangent"), ("peak", "strain_over_sigma_E"),
           ("pre80", "strain_over_sigma_E"), ("pre80", "E_0.5_GPa"), ("pre80", "share_0.9"),
           ("pre80", "share_0.5"))
TANGENT_WINDOW = (0.1, 0.4)  # of P_max, on the rising branch
def gauge(x, y, uy, centre, rho, radius):
    """Mean uy (m) and mean position over R of the spheres near the loaded axis at
    y = centre + rho R: within 0.1 R of the axis and 0.06 R of that height (1 mm at least)."""
    half_width, half_height = max(1e-3, 0.1 * radius), max(1e-3, 0.06 * radius)
    dy = y - centre[1]
    near = (np.abs(x - centre[0]) < half_width) & (np.abs(dy - rho * radius) < half_height)
    if near.sum() < 3:
        return math.nan, math.nan
    return float(uy[near].mean()), float(dy[near].mean() / radius)


def load_width_over_d(sim, state="pre80") -> float:
    """b / D: the x span of the specimen's spheres that touch the top loader at ``state``,
    plus their mean diameter (one sphere under a rod)."""
    p, mask = sim.particles, sim.specimen_mask
    data = sim.snapshots[state].data
    top = ~mask & (p["y0"] > np.median(p["y0"][mask]))
    i, j = np.asarray(data["contact_i"]), np.asarray(data["contact_j"])
    pressed = np.asarray(data["fn"]) != 0.0
    touching = np.concatenate([j[top[i] & mask[j] & pressed], i[top[j] & mask[i] & pressed]])
    x = np.asarray(data["x"])[touching]
    span = x.max() - x.min() + 2.0 * p["r"][touching].mean()
    return min(float(span) / sim.diameter_m, 0.999)


def measure(path: Path, nu: float) -> list:
    sim = load_sim(path)
    p, s = sim.particles, sim.series
    mask = sim.specimen_mask
    D, L = sim.diameter_m, sim.thickness_m
    R = 0.5 * D
    x0, y0 = p["x0"][mask], p["y0"][mask]
    centre = (0.5 * (x0.max() + x0.min()), 0.5 * (y0.max() + y0.min()))
    area = math.pi * p["r"][mask] ** 2
    aggregate_share = float(area[p["phase"][mask] == PHASE_AGGREGATE].sum() / area.sum())
    b_over_d = load_width_over_d(sim, "pre80" if "pre80" in sim.snapshots else "peak")
    factors = {rho: axis_shortening(rho, b_over_d, nu) for rho in (*GAUGES, 1.0)}
    P, v = s["P"], s["v_top"]
    ipk = int(np.argmax(P))
    lo, hi = TANGENT_WINDOW
    rise = slice(0, ipk + 1)
    window = (P[rise] >= lo * P[ipk]) & (P[rise] <= hi * P[ipk])
    if window.sum() < 3:
        print(f"{path}: left out, {window.sum()} outputs between {lo:g} and {hi:g} P_max on "
              f"the rising branch (P_max {P[ipk]:.3g} N at step {s['step'][ipk]})")
        return []
    k0 = np.polyfit(v[rise][window], P[rise][window], 1)[0]
    e_tangent = factors[1.0] * 2.0 * k0 / (math.pi * L)
    rows = []
    for state in ("pre80", "peak"):
        snap = sim.snapshots.get(state)
        if snap is None:
            continue
        sigma = 2.0 * snap.attrs["P"] / (math.pi * D * L)
        uy = np.asarray(snap.data["uy"])[mask]
        row = {"run": f"{path.parent.name}", "state": state, "D_mm": 1e3 * D,
               "b_over_D": b_over_d, "aggregate_share": aggregate_share,
               "sigma_MPa": sigma / 1e6, "v_over_D_percent": 100.0 * snap.attrs["v_top"] / D,
               "broken_bonds": int(s["broken_bonds"][np.searchsorted(s["step"],
                                                                     snap.attrs["step"])]),
               "E_tangent_GPa": e_tangent / 1e9,
               "strain_over_sigma_E": snap.attrs["v_top"] / D / (sigma / e_tangent)}
        for rho in (*GAUGES, 1.0):
            factor = factors[rho]
            if rho < 1.0:
                (u_low, at_low), (u_high, at_high) = (gauge(x0, y0, uy, centre, side * rho, R)
                                                      for side in (-1.0, 1.0))
                shortening = u_low - u_high
                factor = axis_shortening(at_high, b_over_d, nu, rho_low=at_low)
            else:
                shortening = abs(snap.attrs["v_top"])
            row[f"E_{rho:g}_GPa"] = sigma * factor / (shortening / D) / 1e9
            row[f"share_{rho:g}"] = shortening / abs(snap.attrs["v_top"])
            row[f"elastic_share_{rho:g}"] = factors[rho] / factors[1.0]
        row["E_1_over_E_tangent"] = row["E_1_GPa"] / row["E_tangent_GPa"]
        rows.append(row)
    return rows


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sims", nargs="+", type=Path)
    parser.add_argument("--nu", type=float, default=0.2,
                        help="Poisson's ratio of the elastic disc (the paper: 0.21)")
    parser.add_argument("--json", type=Path, help="also write the rows here")
    args = parser.parse_args(argv)
    rows = [row for path in args.sims for row in measure(path, args.nu)]
    cols = ("run", "state", "D_mm", "b_over_D", "aggregate_share", "sigma_MPa",
            "v_over_D_percent", "broken_bonds", "E_tangent_GPa", "strain_over_sigma_E",
            "E_1_GPa", "E_0.9_GPa", "E_0.5_GPa", "share_0.9", "share_0.5")
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for row in rows:
        print("| " + " | ".join(f"{row[c]:.4g}" if isinstance(row[c], float) else str(row[c])
                                for c in cols) + " |")
    print(f"\nthe elastic disc (nu {args.nu:g}): v/D over sigma/E and the shares of v between "
          "+-0.9 R and +-0.5 R")
    for b_over_d in sorted({round(row["b_over_D"], 3) for row in rows}):
        g = {rho: axis_shortening(rho, b_over_d, args.nu) for rho in (*GAUGES, 1.0)}
        print(f"b/D {b_over_d:.3f}: {g[1.0]:.3f}, {g[0.9] / g[1.0]:.3f}, {g[0.5] / g[1.0]:.3f}")
    print("\nper diameter, mean (sd; min-max) over the runs")
    for diameter in sorted({row["D_mm"] for row in rows}):
        for state, key in SUMMARY:
            got = np.array([row[key] for row in rows if row["D_mm"] == diameter
                            and row["state"] == state and np.isfinite(row[key])])
            if got.size:
                spread = f"{got.std(ddof=1):.3g}; " if got.size > 1 else ""
                print(f"D {diameter:g} mm, {state}, {key}: {got.mean():.3g} ({spread}"
                      f"{got.min():.3g}-{got.max():.3g}), {got.size} runs")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
