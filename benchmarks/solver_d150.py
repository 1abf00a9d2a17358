"""A D = 150 mm CT-based disc from the start to past its peak: wall time and rate check.

The sample slice (50 x 60 mm) is tiled 3 x 4 times (grain labels renumbered per tile) and
cropped to a 160 mm square, packed with the default configuration (clusters of 1 mm spheres
for the aggregates, matrix 0.35-2 mm) and cut to a D = 150 mm disc: the "CT slice at that
scale" of issue 4, about 28k particles.  ``--loading plates`` (the default) loads it through
plates of width b = D/6 = 25 mm, as the paper's D = 150 mm disc of the size series (Sect. 8)
and the standard test; ``--loading rod`` through one stiff sphere at each pole (the paper's
CT series, Sect. 4), which bears on one sphere of the rough disc.  It is then loaded with
the paper's material (config/paper.yaml: matrix 15 GPa / T 25 MPa / C 140 MPa, ITZ 12 / 20 /
112, friction 18 deg, damping 0.08) under velocity control, with the automatic time step
(``--dt-safety``, default 0.8, of the global-stiffness critical step), until P falls below
``--stop-fraction`` of P_max after the peak, at the rate ``--velocity`` and, for the
quasi-static check, at half of it.

    python benchmarks/solver_d150.py [--loading plates|rod] [--velocity 0.025] [--threads 2]
        [--work DIR] [--only full|half|both] [--dt-safety 0.8] [--stiffness-rule yade|pair]
        [--json FILE]
    python benchmarks/solver_d150.py --ensemble N [--workers 2] [--velocity 0.025] ...
    python benchmarks/solver_d150.py --zones SIM.h5 [SIM.h5 ...]   (break_zones of old runs)

Prints, per rate: particles, dt, steps, wall time, particle-steps/s, P_max, v at the peak,
the bonds broken and where they broke (:func:`break_zones`); then the relative change of
P_max when the rate is halved.

The peak load of this disc depends on the round-off path by a few per cent (BENCHMARKS.md
``## solver``), so one pair of runs cannot show a rate effect below that.  ``--ensemble N``
runs N members at each rate, member k with ``dt_safety - 0.001 k`` (a change of dt by at most
a few per cent, which only moves the round-off path), on ``--workers`` one-thread processes,
appending each result to ``WORK/ensemble.jsonl`` as it ends (members already there are not
run again), and prints the mean, standard deviation and standard error of P_max per rate
and the change of the mean when the rate is halved, with its standard error.
"""

import argparse
import concurrent.futures
import json
import logging
import multiprocessing
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml
from pack_speed import tile_phase_map  # benchmarks/, the script's own folder

from ctdem.cli import main as ctdem
from ctdem.formats import hdf5
from ctdem.formats.phases import read_phases

ROOT = Path(__file__).resolve().parents[1]


def tiled_phases(src, out, tiles=(3, 4), crop_mm=160.0):
    """Tile the phase map ``tiles`` (rows, columns) times, crop a centred square."""
    phase, label, pixel = read_phases(src)
    big_phase, big_label = tile_phase_map(phase, label, *tiles)
    side = int(round(1e-3 * crop_mm / pixel))
    r0 = (big_phase.shape[0] - side) // 2
    c0 = (big_phase.shape[1] - side) // 2
    crop = np.s_[r0:r0 + side, c0:c0 + side]
    hdf5.write_h5(out, {"phase": (big_phase[crop].astype(np.uint8), "label"),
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


def run(work, velocity, threads, stop_fraction, tag, dt_safety=0.8, stiffness_rule="yade"):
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
    return {"loading": str(attrs.get("loading_kind", "")), "stiffness_rule": stiffness_rule,
            "velocity_m_s": velocity, "dt_safety": dt_safety,
            "threads": threads, "wall_s": wall,
            "particles": particles, "dt_s": float(attrs["dt"]),
            "steps": int(attrs["particle_steps"]) // max(particles, 1),
            "particle_steps_per_s": float(attrs["particle_steps"]) / wall,
            "P_max_N": float(P[k]), "v_peak_mm": 1e3 * float(v[k]),
            "broken_at_peak": int(broken[k]), "P_end_over_P_max": float(P[-1] / P[k]),
            "quasi_static_flag": bool(attrs.get("quasi_static", True)),
            "inertial_number_peak": float(attrs.get("inertial_number_peak", np.nan)),
            "break_zones": zones}


def _ensemble_member(work, velocity, dt_safety, k, stop_fraction, stiffness_rule, tag, jsonl):
    """Member ``k`` of the ensemble on one thread; appends its result to ``jsonl``.

    Its progress lines go to ``WORK/sim_TAG.log``.
    """
    logging.basicConfig(level=logging.INFO, filename=work / f"sim_{tag}.log", force=True)
    res = run(work, velocity, 1, stop_fraction, tag, round(dt_safety - 0.001 * k, 6),
              stiffness_rule)
    res.update(member=tag, dt_safety_base=dt_safety)
    (work / f"sim_{tag}.ckpt.h5").unlink(missing_ok=True)
    with open(jsonl, "a") as fh:
        fh.write(json.dumps(res) + "\n")
    return res


def ensemble_summary(results, velocity):
    """Mean, standard deviation and standard error of P_max at each rate, and the change.

    Returns a dict with ``full`` and ``half`` (``n``, ``mean_N``, ``std_N``, ``se_N``,
    ``wall_median_s``) and ``change_halved`` and ``change_halved_se``, relative to the mean
    at ``velocity`` (first-order propagation of the two standard errors).
    """
    out = {}
    for name, rate in (("full", velocity), ("half", velocity / 2)):
        p = np.array([r["P_max_N"] for r in results if r["velocity_m_s"] == rate])
        walls = [r["wall_s"] for r in results if r["velocity_m_s"] == rate]
        if p.size == 0:
            continue
        std = float(p.std(ddof=1)) if p.size > 1 else float("nan")
        out[name] = {"velocity_m_s": rate, "n": int(p.size), "mean_N": float(p.mean()),
                     "std_N": std, "se_N": float(std / np.sqrt(p.size)),
                     "wall_median_s": float(np.median(walls))}
    if "full" in out and "half" in out:
        f, h = out["full"], out["half"]
        ratio = h["mean_N"] / f["mean_N"]
        out["change_halved"] = ratio - 1
        out["change_halved_se"] = ratio * float(np.hypot(h["se_N"] / h["mean_N"],
                                                         f["se_N"] / f["mean_N"]))
    return out


def ensemble(work, members, workers, velocity, dt_safety, stop_fraction, stiffness_rule,
             only="both", first=0):
    """Run ``members`` perturbed runs at ``velocity`` and at half of it; see the module doc.

    ``only`` (``full``, ``half`` or ``both``) picks the rates; members already in
    ``WORK/ensemble.jsonl``, and those below ``first``, are not run.
    """
    jsonl = work / "ensemble.jsonl"
    done = set()
    if jsonl.is_file():
        done = {json.loads(line)["member"] for line in jsonl.read_text().splitlines()}
    jobs = []
    for k in range(first, members):
        for name, rate in (("full", velocity), ("half", velocity / 2)):
            tag = f"{stiffness_rule}_{rate:g}_dt{dt_safety:g}_{k:02d}"
            if tag not in done and only in (name, "both"):
                jobs.append((work, rate, dt_safety, k, stop_fraction, stiffness_rule, tag,
                             jsonl))
    ctx = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(workers, mp_context=ctx) as pool:
        for fut in concurrent.futures.as_completed([pool.submit(_ensemble_member, *j)
                                                    for j in jobs]):
            r = fut.result()
            print(f"{r['member']}: P_max {r['P_max_N']:.2f} N at v {r['v_peak_mm']:.3f} mm, "
                  f"{r['wall_s']:.0f} s", flush=True)
    results = [json.loads(line) for line in jsonl.read_text().splitlines()]
    results = [r for r in results if r["stiffness_rule"] == stiffness_rule
               and r["dt_safety_base"] == dt_safety
               and r["velocity_m_s"] in (velocity, velocity / 2)]
    return results, ensemble_summary(results, velocity)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--loading", choices=["plates", "rod"], default="plates")
    ap.add_argument("--velocity", type=float, default=0.025, help="top speed (m/s)")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--stop-fraction", type=float, default=0.8)
    ap.add_argument("--work", default=None, help="default $TMPDIR/d150pl (plates), $TMPDIR/d150ct "
                                                  "(rod)")
    ap.add_argument("--only", choices=["full", "half", "both", "none"], default="both")
    ap.add_argument("--dt-safety", type=float, default=0.8,
                    help="dem.dt_safety; another value changes the round-off path, not the "
                         "physics: the scatter of P_max at a fixed rate")
    ap.add_argument("--stiffness-rule", choices=["pair", "yade"], default="yade",
                    help="material.stiffness_rule (yade: YADE's harmonic rule, under which a "
                         "loader 10x stiffer than the matrix gives a contact of about 2 E r)")
    ap.add_argument("--json", default=None)
    ap.add_argument("--zones", nargs="+", metavar="SIM", help="print break_zones of sim files")
    ap.add_argument("--ensemble", type=int, default=0, metavar="N",
                    help="N perturbed one-thread runs per rate (see the module doc)")
    ap.add_argument("--workers", type=int, default=2, help="processes for --ensemble")
    ap.add_argument("--first", type=int, default=0, metavar="K",
                    help="--ensemble runs members K..N-1 only (beside a running ensemble)")
    args = ap.parse_args()
    if args.zones:
        import h5py

        for path in args.zones:
            with h5py.File(path) as h5:
                k = int(np.argmax(h5["series/P"][()]))
                print(path, json.dumps(break_zones(h5, k)))
        return
    logging.basicConfig(level=logging.WARNING)
    work = Path(args.work or Path(tempfile.gettempdir()) / {"plates": "d150pl", "rod": "d150ct"}[args.loading])
    work.mkdir(parents=True, exist_ok=True)
    if not (work / "specimen.h5").is_file():
        tiled_phases(ROOT / "results" / "mortar" / "phases.h5", work / "phases.h5")
        if ctdem(["pack", str(work / "phases.h5"), "-o", str(work / "assembly.h5")]) != 0:
            raise SystemExit("pack failed")
        (work / "cut.yaml").write_text(yaml.safe_dump({"specimen": {"loading": args.loading}}))
        if ctdem(["cut", str(work / "assembly.h5"), "--diameter-mm", "150", "--config",
                  str(work / "cut.yaml"), "-o", str(work / "specimen.h5")]) != 0:
            raise SystemExit("cut failed")
    if args.ensemble:
        results, summary = ensemble(work, args.ensemble, args.workers, args.velocity,
                                    args.dt_safety, args.stop_fraction, args.stiffness_rule,
                                    args.only, args.first)
        print(json.dumps(summary, indent=1))
        if args.json:
            Path(args.json).write_text(json.dumps({"summary": summary, "runs": results},
                                                  indent=1))
        return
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
