"""Cross-check of ctdem's solver against YADE on the same packing (not part of CI).

Reads ../shared/reference/yade-d07-seed2 beside the checkout (a 50 mm disc of 949 spheres exported from YADE,
its bonds and YADE's P-v curve), runs it with ``stiffness_rule: yade``, ``yade_compat: true``,
YADE's dt, damping and loading speed, and compares: bond table (u0, kn, ks, strengths), the
elastic branch, the first local failure and the global peak.  Writes result.json, result.md
and curve.png beside this script.

    python benchmarks/yade_crosscheck/run.py [--reference DIR] [--threads N] [--bonding-step]
        [--yade-curve CSV --tag NAME] [--bearing-mm H --bearing-factor F [--bearing-x-mm W]
        --yade-bonds BONDS_CSV] [--yade-breaks BREAKS_CSV] [--dt-factor X] [--max-mm V]
        [--stop-fraction f]

Bearing zones (result.md, section 4; off by default), as ``yade_run.py --bearing-mm H``: the
flags set the solver's ``material.bearing_zone_mm`` = H, ``bearing_zone_factor`` = F and
``bearing_zone_half_width_mm`` = W (0: null, the whole width; ctdem.dem.bearing): the bonds
whose two spheres both have their centre at ``|y| > 25 mm - H`` (and ``|x| < W`` when W > 0)
get F times their tensile and shear strength (YADE takes min(C1, C2) min(R1, R2)^2, so these
are exactly the bonds YADE makes strong).  ``--yade-bonds`` (yade_run.py's ``<out>_bonds.csv``)
compares the strengths with YADE's normalAdhesion / shearAdhesion, strong bonds included.
``--dt-factor`` multiplies dt (round-off-level perturbation), ``--max-mm`` is the displacement
limit (default 0.332 mm), ``--stop-fraction`` ends the run once P < f P_max past the peak,
``--yade-breaks`` (yade_run.py's ``<out>_breaks.csv``) counts YADE's broken bonds by region.
The bearing-zone runs also report same-step P differences (both write every 100 steps) and the
broken bonds by region at the peak; the figure gets a zoom on the peak.  Example (section 4):

    python benchmarks/yade_crosscheck/run.py --threads 1 --bearing-mm 4 --bearing-factor 10 \
        --max-mm 0.16 --yade-curve benchmarks/yade_crosscheck/yade_bearing_curve.csv \
        --yade-bonds benchmarks/yade_crosscheck/yade_bearing_bonds.csv \
        --yade-breaks benchmarks/yade_crosscheck/yade_bearing_breaks.csv --tag _bearing

result.md (by hand) explains the outcome; result_run*.md and result*.json are written here.
"""

import argparse
import json
import logging
import sys
import time
from pathlib import Path

import numba
import numpy as np
import pandas as pd

from ctdem.config import validate_config
from ctdem.dem.driver import run_scene
from ctdem.dem.layout import SC_V_TOP
from ctdem.dem.scene import build_scene, materials_from_config

#: the reference scene in the shared data folder beside the checkout
REFERENCE = Path(__file__).resolve().parents[3] / "shared" / "reference" / "yade-d07-seed2"

HERE = Path(__file__).resolve().parent
CONFIG = {
    "material": {"stiffness_rule": "yade", "matrix_E_GPa": 15.0, "itz_E_GPa": 15.0, "nu": 0.2,
                 "matrix_T_MPa": 25.0, "matrix_C_MPa": 140.0, "itz_T_MPa": 25.0,
                 "itz_C_MPa": 140.0, "friction_deg": 18.0, "density_kg_m3": 2600.0,
                 "bond_tolerance": 1.0, "loading_stiffness_factor": 10.0},
    # dt: YADE's 0.5 PWaveTimeStep to the last bit (the README rounds it to 7.317e-8 s)
    "dem": {"control": "velocity", "velocity_m_s": 0.0125, "damping": 0.08,
            "dt_s": 7.317035786507623e-08,
            "dt_include_kr": False, "yade_compat": True, "max_displacement_mm": 0.332,
            "stop_fraction": 0.0, "stop_cmod_over_d": None, "output_every_steps": 100,
            "progress_every_steps": 50000,
            "checkpoint_every_steps": 10 ** 9},
}


def load(ref):
    spec = pd.read_csv(ref / "specimen.csv")
    cfg = validate_config(CONFIG)
    phase = spec["phase"].map({"matrix": 1, "aggregate": 2, "load_top": 3,
                               "load_bottom": 3}).to_numpy()
    top = np.flatnonzero(spec["phase"] == "load_top")
    bottom = np.flatnonzero(spec["phase"] == "load_bottom")
    # YADE measured P on the top sphere; no CMOD gauge in this check
    scene = build_scene(spec["x_m"], spec["y_m"], spec["r_m"], phase, spec["cluster"],
                        materials=materials_from_config(cfg["material"]), top=top,
                        bottom=bottom, diameter_m=0.05, thickness_m=1e-3, source="specimen.csv")
    return scene, cfg


def bonding_step(state, cfg):
    """Start as the reference run started (see result.md): a ``prepared`` hook of run_scene.

    The reference made its bonds by running YADE's step 0 with ``setCohesionNow`` and
    ``unp = 0`` (every bond pushes with ``kn * u0`` for one step: a velocity kick), and set
    ``unp`` to the initial overlap only after that step.  This runs ctdem's step 0 the same
    way (``u0 = 0`` on the bonds for one step, the top loader already moving), then restores
    u0.  The step counts as step 1, as in YADE.
    """
    u0 = state.inter["u0"].copy()
    state.inter["u0"][state.inter["bond"] >= 0] = 0.0
    state.sc[SC_V_TOP] = cfg["dem"]["velocity_m_s"]
    state.advance(1)
    state.inter["u0"][:] = u0


def compare_yade_bonds(sim_path, path, ref):
    """Strengths of every bond against YADE's normalAdhesion / shearAdhesion (yade_run.py).

    A bond is "strong" where its strength is above 1.5 times the plain-material strength of
    the reference's yade_bonds.csv (T min(R)^2), in YADE's table and in ctdem's.
    """
    import h5py

    yb = pd.read_csv(path)
    base = pd.read_csv(ref / "yade_bonds.csv")[["i", "j", "tensile_strength_N",
                                                "shear_cohesion_N"]]
    with h5py.File(sim_path) as h5:
        ours = pd.DataFrame({k: h5[f"bonds/{k}"][()] for k in
                             ("i", "j", "u0", "kn", "ks", "tensile_strength", "shear_cohesion")})
    m = ours.merge(yb, on=["i", "j"], how="outer", suffixes=("", "_yade"), indicator=True)
    both = m["_merge"] == "both"
    c = m[both].merge(base, on=["i", "j"])
    y_strong = (c["normalAdhesion"] / c["tensile_strength_N"] > 1.5).to_numpy()
    o_strong = (c["tensile_strength"] / c["tensile_strength_N"] > 1.5).to_numpy()
    rel = lambda a, b: float(np.max(np.abs(c[a] / c[b] - 1)))  # noqa: E731
    return {"common": int(both.sum()), "ours": int(len(ours)), "yade": int(len(yb)),
            "max_rel_diff_T": rel("tensile_strength", "normalAdhesion"),
            "max_rel_diff_C": rel("shear_cohesion", "shearAdhesion"),
            "max_rel_diff_kn": rel("kn", "kn_yade"), "max_rel_diff_ks": rel("ks", "ks_yade"),
            "max_rel_diff_u0": rel("u0", "unp"),
            "yade_strong_bonds": int(y_strong.sum()), "ctdem_strong_bonds": int(o_strong.sum()),
            "same_strong_set": bool(np.array_equal(y_strong, o_strong)),
            "strong_T_over_plain_T": [float(np.min(c["normalAdhesion"][y_strong]
                                                   / c["tensile_strength_N"][y_strong])),
                                      float(np.max(c["normalAdhesion"][y_strong]
                                                   / c["tensile_strength_N"][y_strong]))],
            "examples": c[y_strong].head(4)[["i", "j", "normalAdhesion", "tensile_strength",
                                             "shearAdhesion", "shear_cohesion"]]
            .to_dict("records")}


def regions(scene, bi, bj, mask, band_mm=3.0, cap_mm=5.0):
    """Count of the ``mask`` bonds by where their midpoint is (initial positions)."""
    xm = 0.5 * (scene.x[bi] + scene.x[bj])
    ym = 0.5 * (scene.y[bi] + scene.y[bj])
    cap = np.abs(ym) > 1e-3 * (25.0 - cap_mm)
    band = (np.abs(xm) < 1e-3 * band_mm) & ~cap
    return {f"central_band_|x|<{band_mm:g}mm": int(np.sum(mask & band)),
            f"near_loaders_|y|>{25 - cap_mm:g}mm": int(np.sum(mask & cap)),
            "elsewhere": int(np.sum(mask & ~band & ~cap))}


def compare_bonds(sim_path, ref):
    import h5py

    yb = pd.read_csv(ref / "yade_bonds.csv")
    with h5py.File(sim_path) as h5:
        ours = pd.DataFrame({k: h5[f"bonds/{k}"][()] for k in
                             ("i", "j", "u0", "kn", "ks", "tensile_strength", "shear_cohesion")})
    m = ours.merge(yb, on=["i", "j"], how="outer", indicator=True)
    both = m["_merge"] == "both"
    rel = lambda a, b: float(np.max(np.abs(m.loc[both, a] / m.loc[both, b] - 1)))  # noqa: E731
    return {"ours": int(len(ours)), "yade": int(len(yb)), "common": int(both.sum()),
            "max_rel_diff_kn": rel("kn", "kn_N_per_m"), "max_rel_diff_ks": rel("ks", "ks_N_per_m"),
            "max_rel_diff_u0": rel("u0", "u0_m"),
            "max_rel_diff_T": rel("tensile_strength", "tensile_strength_N"),
            "max_rel_diff_C": rel("shear_cohesion", "shear_cohesion_N")}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reference", default=str(REFERENCE))
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--bonding-step", action="store_true",
                        help="start as the reference run did (YADE's step 0 with unp = 0)")
    parser.add_argument("--yade-curve", default=None,
                        help="a curve from yade_run.py to compare with instead of the "
                             "reference's yade_curve.csv (same columns)")
    parser.add_argument("--tag", default="", help="suffix of the output files")
    parser.add_argument("--bearing-mm", type=float, default=0.0,
                        help="bearing zones of height H (mm): F x strength (0 = off)")
    parser.add_argument("--bearing-factor", type=float, default=10.0)
    parser.add_argument("--bearing-x-mm", type=float, default=0.0,
                        help="restrict the zones to |x| < this (mm; 0 = no restriction)")
    parser.add_argument("--yade-bonds", default=None,
                        help="yade_run.py's <out>_bonds.csv: compare the bond strengths")
    parser.add_argument("--yade-breaks", default=None,
                        help="yade_run.py's <out>_breaks.csv: broken bonds by region")
    parser.add_argument("--dt-factor", type=float, default=1.0, help="dt x this")
    parser.add_argument("--max-mm", type=float, default=0.332, help="displacement limit (mm)")
    parser.add_argument("--stop-fraction", type=float, default=0.0,
                        help="stop once P < this * P_max past the peak (0 = off)")
    args = parser.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(name)s: %(message)s")
    numba.set_num_threads(args.threads)
    ref = Path(args.reference)
    CONFIG["dem"]["dt_s"] *= args.dt_factor
    CONFIG["dem"]["max_displacement_mm"] = args.max_mm
    CONFIG["dem"]["stop_fraction"] = args.stop_fraction
    if args.bonding_step:
        # the kick's energy enters without external work: no energy check in this mode
        CONFIG["dem"]["residual_limit"] = None
    if args.bearing_mm > 0:  # the solver's bearing zones (ctdem.dem.bearing)
        CONFIG["material"].update(bearing_zone_mm=args.bearing_mm,
                                  bearing_zone_factor=args.bearing_factor,
                                  bearing_zone_half_width_mm=args.bearing_x_mm or None)
    scene, cfg = load(ref)
    out = HERE / f"sim{args.tag}.h5"
    t0 = time.monotonic()
    res = run_scene(scene, cfg, out, prepared=bonding_step if args.bonding_step else None)
    wall = time.monotonic() - t0
    import h5py

    with h5py.File(out) as h5:
        v = h5["series/v_top"][()]
        P = h5["series/P"][()]
        broken = h5["series/broken_bonds"][()]
        steps = int(h5["series/step"][-1])
        e = {k: h5[f"series/energy/{k}"][()] for k in ("W", "residual")}
    yade = pd.read_csv(args.yade_curve or ref / "yade_curve.csv")
    ipk = int(np.argmax(P))
    ypk = int(yade["P_N"].idxmax())
    first = int(np.argmax(broken > 0))
    yfirst = int(np.argmax(yade["broken_bonds"].to_numpy() > 0))
    # first local failure: the highest P before the first drop of P by half
    def first_failure(vv, pp):
        run_max = np.maximum.accumulate(pp)
        drop = np.flatnonzero((pp < 0.5 * run_max) & (run_max > 5.0))
        k = drop[0] if drop.size else len(pp) - 1
        j = int(np.argmax(pp[:k + 1]))
        return float(pp[j]), float(vv[j])
    ff = first_failure(v, P)
    yff = first_failure(yade["v_m"].to_numpy(), yade["P_N"].to_numpy())
    # elastic branch: P at the same displacements before the first break
    vmax = min(v[first], yade["v_m"].iloc[yfirst]) * 0.9
    grid = np.linspace(0.1 * vmax, vmax, 20)
    ours_el = np.interp(grid, v, P)
    yade_el = np.interp(grid, yade["v_m"], yade["P_N"])
    result = {
        "P_max_N": float(P[ipk]), "v_peak_mm": float(1e3 * v[ipk]),
        "yade_P_max_N": float(yade["P_N"].iloc[ypk]),
        "yade_v_peak_mm": float(1e3 * yade["v_m"].iloc[ypk]),
        "P_max_rel_diff": float(P[ipk] / yade["P_N"].iloc[ypk] - 1),
        "first_failure_P_N": ff[0], "first_failure_v_mm": 1e3 * ff[1],
        "yade_first_failure_P_N": yff[0], "yade_first_failure_v_mm": 1e3 * yff[1],
        "first_break_v_mm": float(1e3 * v[first]),
        "yade_first_break_v_mm": float(1e3 * yade["v_m"].iloc[yfirst]),
        "elastic_branch_max_rel_diff": float(np.max(np.abs(ours_el / yade_el - 1))),
        "broken_at_peak": int(broken[ipk]), "yade_broken_at_peak": int(yade["broken_bonds"].iloc[ypk]),
        "broken_end": int(broken[-1]), "yade_broken_end": int(yade["broken_bonds"].iloc[-1]),
        "residual_over_W_at_peak": float(e["residual"][ipk] / e["W"][ipk]),
        "steps": steps, "wall_s": wall, "particle_steps_per_s": 949 * steps / wall,
        "bonds": compare_bonds(out, ref), "threads": args.threads, "stop": res["reason"],
    }
    result["v_peak_rel_diff"] = result["v_peak_mm"] / result["yade_v_peak_mm"] - 1
    # same-step comparison (both write every 100 steps): the elastic branch (before the first
    # break of either) and the curve up to the earlier of the two peaks, relative to P_max
    with h5py.File(out) as h5:
        sstep = h5["series/step"][()]
    both = pd.DataFrame({"step": sstep, "P": P}).merge(yade[["step", "P_N", "broken_bonds"]],
                                                       on="step")
    nb = np.interp(both["step"], sstep, broken)
    el = (nb == 0) & (both["broken_bonds"] == 0) & (both["P_N"].abs() > 1.0)
    upto = both["step"] <= min(int(sstep[ipk]), int(yade["step"].iloc[ypk]))
    if el.any():  # no common steps with the reference's curve (rows at 101, 201, ...)
        result["elastic_same_step_max_rel_diff"] = float(np.max(np.abs(both["P"][el]
                                                                       / both["P_N"][el] - 1)))
        result["to_peak_same_step_max_abs_diff_over_Pmax"] = float(
            np.max(np.abs(both["P"][upto] - both["P_N"][upto])) / yade["P_N"].iloc[ypk])
    # first load drop of more than 10 % (a local failure before the peak)
    def first_drop(vv, pp, frac=0.1):
        run_max = np.maximum.accumulate(pp)
        d = np.flatnonzero((pp < (1 - frac) * run_max) & (run_max > 5.0))
        j = int(np.argmax(pp[:d[0] + 1])) if d.size else int(np.argmax(pp))
        return float(pp[j]), float(1e3 * vv[j])
    result["first_10pct_drop_P_N_v_mm"] = first_drop(v, P)
    result["yade_first_10pct_drop_P_N_v_mm"] = first_drop(yade["v_m"].to_numpy(),
                                                          yade["P_N"].to_numpy())
    if args.bearing_mm > 0:
        result["bearing"] = {"H_mm": args.bearing_mm, "F": args.bearing_factor,
                             "x_mm": args.bearing_x_mm}
        # the strong bonds have F x the strengths of yade_bonds.csv (a plain-material table)
        result["bonds"].pop("max_rel_diff_T")
        result["bonds"].pop("max_rel_diff_C")
    if args.yade_bonds:
        result["yade_bonds"] = compare_yade_bonds(out, args.yade_bonds, ref)
    with h5py.File(out) as h5:
        bstep = h5["bonds/break_step"][()]
        bi, bj = h5["bonds/i"][()], h5["bonds/j"][()]
        pk_step = int(h5["series/step"][ipk])
    result["broken_by_region_at_peak"] = regions(scene, bi, bj, (bstep >= 0) & (bstep <= pk_step))
    result["broken_by_region_end"] = regions(scene, bi, bj, bstep >= 0)
    if args.yade_breaks:
        yb = pd.read_csv(args.yade_breaks)
        ystep = int(yade["step"].iloc[ypk])
        key = dict(zip(zip(bi, bj), range(bi.size)))
        k = np.array([key[(i, j)] for i, j in zip(yb["i"], yb["j"])])
        st = np.full(bi.size, -1)
        st[k] = yb["break_row_step"].to_numpy()
        result["yade_broken_by_region_at_peak"] = regions(scene, bi, bj, (st >= 0) & (st <= ystep))
        result["yade_broken_by_region_end"] = regions(scene, bi, bj, st >= 0)
    (HERE / f"result{args.tag}.json").write_text(json.dumps(result, indent=2))
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2 if args.bearing_mm > 0 else 1,
                                 figsize=(10 if args.bearing_mm > 0 else 6, 4), squeeze=False)
        axes = axes[0]
        for k, ax in enumerate(axes):
            ax.plot(1e3 * yade["v_m"], yade["P_N"], label="YADE 2023.02a", lw=1.5)
            ax.plot(1e3 * v, P, "--", label="ctdem (yade_compat)", lw=1)
            ax.set_xlabel("top displacement v (mm)")
            ax.set_ylabel("P (N)")
            if k == 1:  # zoom on the peak
                vp = result["yade_v_peak_mm"]
                ax.set_xlim(vp - 0.05, vp + 0.005)
                ax.set_ylim(0.7 * result["yade_P_max_N"], 1.03 * result["yade_P_max_N"])
                ax.set_title("near the peak")
            elif args.bearing_mm > 0:
                ax.set_title(f"bearing zones H = {args.bearing_mm:g} mm, "
                             f"F = {args.bearing_factor:g}")
        axes[0].legend()
        fig.tight_layout()
        fig.savefig(HERE / f"curve{args.tag}.png", dpi=120)
    except Exception as exc:  # pragma: no cover - the figure is optional
        logging.warning("no figure: %s", exc)
    lines = ["# YADE cross-check result", "", "Command: `python benchmarks/yade_crosscheck/run.py "
             + " ".join(sys.argv[1:]) + "`", "", "| quantity | ctdem | YADE |", "|---|---|---|"]
    for key in ("P_max_N", "v_peak_mm", "first_failure_P_N", "first_failure_v_mm",
                "first_break_v_mm", "broken_at_peak", "broken_end"):
        lines.append(f"| {key} | {result[key]:.4g} | {result['yade_' + key]:.4g} |")
    lines += ["", f"P_max relative difference: {100 * result['P_max_rel_diff']:+.2f} %",
              f"Elastic branch (before the first break), max relative difference: "
              f"{100 * result['elastic_branch_max_rel_diff']:.3f} %",
              f"v at peak relative difference: {100 * result['v_peak_rel_diff']:+.2f} %",
              f"Bonds: {json.dumps(result['bonds'])}",
              f"Energy residual / W at the peak: {100 * result['residual_over_W_at_peak']:.2f} % "
              "(yade_compat books damping on the driven loader, as YADE)",
              f"Wall: {wall:.0f} s for {steps} steps ({result['particle_steps_per_s']:.3g} "
              "particle-steps/s, shared 2-core VM)"]
    for key in ("elastic_same_step_max_rel_diff", "to_peak_same_step_max_abs_diff_over_Pmax",
                "first_10pct_drop_P_N_v_mm", "yade_first_10pct_drop_P_N_v_mm",
                "bearing", "yade_bonds", "broken_by_region_at_peak", "broken_by_region_end",
                "yade_broken_by_region_at_peak", "yade_broken_by_region_end"):
        if key in result:
            lines.append(f"{key}: {json.dumps(result[key])}")
    (HERE / f"result_run{args.tag}.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
