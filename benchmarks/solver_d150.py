"""A D = 150 mm CT-based disc from the start to past its (first) peak: wall time and rate check.

The sample slice (50 x 60 mm) is tiled 3 x 4 times (grain labels renumbered per tile) and
cropped to a 160 mm square, packed with the default configuration (clusters of 1 mm spheres
for the aggregates, matrix 0.35-2 mm) and cut to a D = 150 mm disc with rod loading: the "CT
slice at that scale" of issue 4, about 30k particles.  It is then loaded with the paper's
material (config/paper.yaml: matrix 15 GPa / T 25 MPa / C 140 MPa, ITZ 12 / 20 / 112,
friction 18 deg, damping 0.08) under velocity control, with the automatic time step
(``--dt-safety``, default 0.8, of the global-stiffness critical step), until P falls below
``--stop-fraction`` of P_max after the peak, at the rate ``--velocity`` and, for the
quasi-static check, at half of it.

    python benchmarks/solver_d150.py [--velocity 0.02] [--threads 2] [--work /tmp/d150ct]
        [--only full|half|both] [--dt-safety 0.8] [--stiffness-rule pair|yade] [--json FILE]
    python benchmarks/solver_d150.py --zones SIM.h5 [SIM.h5 ...]   (break_zones of old runs)

Prints, per rate: particles, dt, steps, wall time, particle-steps/s, P_max, v at the peak,
the bonds broken and where they broke (:func:`break_zones`); then the relative change of
P_max when the rate is halved.
"""

import argparse
import json
import logging
import time
from pathlib import Path

import numpy as np
import yaml

from ctdem import io
from ctdem.cli import main as ctdem
from ctdem.pack import read_phases
from pack_speed import tile_phase_map  # benchmarks/, the script's own folder

ROOT = Path(__file__).resolve().parents[1]


def tiled_phases(src, out, tiles=(3, 4), crop_mm=160.0):
    """Tile the phase map ``tiles`` (rows, columns) times, crop a centred square."""
    phase, label, pixel = read_phases(src)
    big_phase, big_label = tile_phase_map(phase, label, *tiles)
    side = int(round(1e-3 * crop_mm / pixel))
    r0 = (big_phase.shape[0] - side) // 2
    c0 = (big_phase.shape[1] - side) // 2
    crop = np.s_[r0:r0 + side, c0:c0 + side]
    io.write_h5(out, {"phase": (big_phase[crop].astype(np.uint8), "label"),
                      "aggregate_label": (big_label[crop].astype(np.int32), "label")},
                attrs={"pixel_size_m": pixel, "tiled_from": str(src),
                       "tiles": list(tiles), "crop_mm": crop_mm})


def break_zones(h5, k_peak, zone=10e-3):
    """Bonds broken before and after output row ``k_peak``, by where they lie.

    A bond's place is the midpoint of its spheres' initial centres: ``pole`` within ``zone``
    (m) of the top or bottom of the disc, ``centre`` within ``zone`` of the vertical centre
    line and not at a pole.  A split leaves most of the bonds broken after the peak in the
    centre; a failure under a loader, at a pole.
    """
    x0 = h5["particles/x0"][()]
    y0 = h5["particles/y0"][()]
    bi = h5["bonds/i"][()]
    bj = h5["bonds/j"][()]
    when = h5["bonds/break_step"][()]
    peak_step = int(h5["series/step"][k_peak])
    xm = 0.5 * (x0[bi] + x0[bj])
    ym = 0.5 * (y0[bi] + y0[bj])
    pole = np.abs(ym) > 0.5 * float(h5.attrs["diameter_m"]) - zone
    centre = (np.abs(xm) < zone) & ~pole
    out = {}
    for name, sel in (("before_peak", (when >= 0) & (when < peak_step)),
                      ("after_peak", when >= peak_step)):
        out[name] = {"broken": int(sel.sum()), "pole": int((sel & pole).sum()),
                     "centre": int((sel & centre).sum())}
    return out


def run(work, velocity, threads, stop_fraction, tag, dt_safety=0.8, stiffness_rule="pair"):
    """``ctdem simulate`` of the D150 disc at ``velocity``; returns the measured figures."""
    import h5py

    paper = yaml.safe_load((ROOT / "config" / "paper.yaml").read_text())
    cfg = {"material": dict(paper["material"], stiffness_rule=stiffness_rule),
           "dem": {"control": "velocity", "velocity_m_s": velocity, "damping": 0.08,
                   "dt_s": None, "dt_safety": dt_safety, "stop_fraction": stop_fraction,
                   "output_every_steps": 500, "progress_every_steps": 20000,
                   "checkpoint_every_steps": 10 ** 9, "max_steps": 3_000_000}}
    cfg_path = work / f"sim_{tag}.yaml"
    cfg_path.write_text(yaml.safe_dump(cfg))
    sim = work / f"sim_{tag}.h5"
    start = time.perf_counter()
    rc = ctdem(["simulate", str(work / "specimen.h5"), "--config", str(cfg_path), "-o",
                str(sim), "--threads", str(threads)])
    wall = time.perf_counter() - start
    if rc != 0:
        raise SystemExit(f"simulate failed ({rc})")
    with h5py.File(sim) as h5:
        P = h5["series/P"][()]
        v = h5["series/v_top"][()]
        broken = h5["series/broken_bonds"][()]
        particles = int(h5["particles/x0"].shape[0])
        attrs = dict(h5.attrs)
        k = int(np.argmax(P))
        zones = break_zones(h5, k)
    return {"stiffness_rule": stiffness_rule, "velocity_m_s": velocity, "dt_safety": dt_safety,
            "threads": threads, "wall_s": wall,
            "particles": particles, "dt_s": float(attrs["dt"]),
            "steps": int(attrs["particle_steps"]) // max(particles, 1),
            "particle_steps_per_s": float(attrs["particle_steps"]) / wall,
            "P_max_N": float(P[k]), "v_peak_mm": 1e3 * float(v[k]),
            "broken_at_peak": int(broken[k]), "P_end_over_P_max": float(P[-1] / P[k]),
            "quasi_static_flag": bool(attrs.get("quasi_static", True)), "break_zones": zones}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--velocity", type=float, default=0.02, help="top speed (m/s)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--stop-fraction", type=float, default=0.8)
    ap.add_argument("--work", default="/tmp/d150ct")
    ap.add_argument("--only", choices=["full", "half", "both", "none"], default="both")
    ap.add_argument("--dt-safety", type=float, default=0.8,
                    help="dem.dt_safety; another value changes the round-off path, not the "
                         "physics: the scatter of P_max at a fixed rate")
    ap.add_argument("--stiffness-rule", choices=["pair", "yade"], default="pair",
                    help="material.stiffness_rule (yade: YADE's harmonic rule, under which a "
                         "loader 10x stiffer than the matrix gives a contact of about 2 E r)")
    ap.add_argument("--json", default=None)
    ap.add_argument("--zones", nargs="+", metavar="SIM", help="print break_zones of sim files")
    args = ap.parse_args()
    if args.zones:
        import h5py

        for path in args.zones:
            with h5py.File(path) as h5:
                k = int(np.argmax(h5["series/P"][()]))
                print(path, json.dumps(break_zones(h5, k)))
        return
    logging.basicConfig(level=logging.WARNING)
    work = Path(args.work)
    work.mkdir(parents=True, exist_ok=True)
    if not (work / "specimen.h5").is_file():
        tiled_phases(ROOT / "results" / "mortar" / "phases.h5", work / "phases.h5")
        if ctdem(["pack", str(work / "phases.h5"), "-o", str(work / "assembly.h5")]) != 0:
            raise SystemExit("pack failed")
        if ctdem(["cut", str(work / "assembly.h5"), "--diameter-mm", "150", "-o",
                  str(work / "specimen.h5")]) != 0:
            raise SystemExit("cut failed")
    out = {}
    if args.only in ("full", "both"):
        out["full"] = run(work, args.velocity, args.threads, args.stop_fraction, "full",
                          args.dt_safety, args.stiffness_rule)
        print(json.dumps(out["full"]), flush=True)
    if args.only in ("half", "both"):
        out["half"] = run(work, args.velocity / 2, args.threads, args.stop_fraction, "half",
                          args.dt_safety, args.stiffness_rule)
        print(json.dumps(out["half"]), flush=True)
    if "full" in out and "half" in out:
        out["P_max_change_halved"] = out["half"]["P_max_N"] / out["full"]["P_max_N"] - 1
        print(f"P_max change when the rate is halved: {100 * out['P_max_change_halved']:+.2f} %")
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
