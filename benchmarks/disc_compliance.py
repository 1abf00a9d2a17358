"""Where a Brazilian disc's displacement comes from: the disc's interior, its rim, the loaders.

For each sim.h5, the platen displacement v at two states (``pre80`` on the rising branch and
``peak``) is set against the shortening of the loaded diameter between gauges inside the disc
(the mean ``uy`` of the spheres near the axis at y = +-rho R), and each is turned into the
Young's modulus an elastic disc under the same arc load would need to show it:

    E_rho = sigma_s g(rho) / (delta_rho / D),    g(rho) = -1/2 int_{-rho}^{rho} (s_y - nu s_x) drho'

with sigma_s = 2 P / (pi D L) and (s_x, s_y) Hondros's axis stresses per unit sigma_s
(``ctdem.analysis.elastic_disc``) for an arc of half-angle asin(b / D), b the width over
which the specimen touches the top loader on the rising branch.
rho = 1 is v itself.  Where E_0.5 of two sizes agree but E_1 does not, the difference lies in
the outer half of the disc and its contact with the loaders; where E_0.5 differs, it lies in
the material.  Also the rising branch's tangent between 10 and 40 % of P_max as E_1, v/D over
sigma_s / E of that tangent (g(1) for an elastic disc; free of the out-of-plane length L, which
divides both sigma_s and E), the bonds broken by each state, and the area share of aggregate in
the disc.  (BENCHMARKS.md, paper,
"the strain at the peak against the size".)

    python benchmarks/disc_compliance.py results/paper/ct/D*_s0/sim.h5 --nu 0.2
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from ctdem.analysis.elastic_disc import hondros_axis_stresses
from ctdem.codes import PHASE_AGGREGATE
from ctdem.formats.sim import load_sim

GAUGES = (0.5, 0.9)  # rho of the interior gauges
TANGENT_WINDOW = (0.1, 0.4)  # of P_max, on the rising branch
# composite Gauss-Legendre along the diameter: node spacing 2e-4 R, for arcs down to b / D ~ 1e-3
QUADRATURE_ORDER, QUADRATURE_SEGMENTS = 32, 256


def axis_shortening_factor(rho: float, load_width_over_d: float, nu: float) -> float:
    """g(rho): the elastic shortening between +-rho R over D, per sigma_s / E."""
    alpha = math.asin(load_width_over_d)
    pressure = math.pi / (2.0 * math.sin(alpha))  # per unit sigma_s = P / (pi R L)
    base, base_weights = np.polynomial.legendre.leggauss(QUADRATURE_ORDER)
    edges = np.linspace(-rho, rho, QUADRATURE_SEGMENTS + 1)
    half = 0.5 * np.diff(edges)[:, None]
    nodes = (0.5 * (edges[:-1] + edges[1:]))[:, None] + half * base
    sx, sy = hondros_axis_stresses(nodes.ravel(), alpha, pressure)
    return float(-0.5 * np.sum((half * base_weights).ravel() * (sy - nu * sx)))


def gauge_uy(x, y, uy, centre, rho, radius):
    """Mean uy of the spheres near the loaded axis at y = centre + rho R (m)."""
    half_width = max(2.5e-3, 0.1 * radius)
    near = (np.abs(x - centre[0]) < half_width) & (np.abs(y - centre[1] - rho * radius) < 1.5e-3)
    if near.sum() < 3:
        return math.nan
    return float(uy[near].mean())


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
    factors = {rho: axis_shortening_factor(rho, b_over_d, nu) for rho in (*GAUGES, 1.0)}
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
            if rho < 1.0:
                shortening = (gauge_uy(x0, y0, uy, centre, -rho, R)
                              - gauge_uy(x0, y0, uy, centre, rho, R))
            else:
                shortening = abs(snap.attrs["v_top"])
            row[f"E_{rho:g}_GPa"] = sigma * factors[rho] / (shortening / D) / 1e9
            row[f"share_{rho:g}"] = shortening / abs(snap.attrs["v_top"])
            row[f"elastic_share_{rho:g}"] = factors[rho] / factors[1.0]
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
        g = {rho: axis_shortening_factor(rho, b_over_d, args.nu) for rho in (*GAUGES, 1.0)}
        print(f"b/D {b_over_d:.3f}: {g[1.0]:.3f}, {g[0.9] / g[1.0]:.3f}, {g[0.5] / g[1.0]:.3f}")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
