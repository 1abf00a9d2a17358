"""The speed/accuracy trade study: specimens, one run per setting, table, figures, presets.

Used by the rules of benchmarks/trade/Snakefile (thin scripts in scripts/). Every run is the
same call as ``ctdem pack/cut/simulate/analyze`` with a configuration written beside its
output (``config.yaml``), so any row of the table can be re-run by hand.
"""

from __future__ import annotations

import copy
import json
import logging
import math
from pathlib import Path

import h5py
import numpy as np
import yaml

log = logging.getLogger("trade")

ROOT = Path(__file__).resolve().parents[2]
#: the dem keys a preset sets (the knobs; output cadence and limits stay the user's)
KNOBS = ("control", "velocity_m_s", "cmod_rate_m_s", "servo_max_velocity_m_s", "dt_safety",
         "damping", "mass_scaling")
#: metric name in the table -> key in metrics.json
METRICS = {"sigma_max": "sigma_max_MPa", "v_over_D_peak": "v_over_D_peak",
           "alpha": "alpha_deg", "fpz_width": "fpz_width_mm",
           "broken_bonds_peak": "broken_bonds_peak"}


def _base_config():
    with open(ROOT / "config" / "config.yaml") as fh:
        return yaml.safe_load(fh)


def _write_config(path, cfg):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(cfg, sort_keys=False))
    return path


def make_specimen(spec, grading, diameter, phases, output):
    """Pack and cut specimen ``spec`` (``ct25`` or ``rnd40s<seed>``) with a matrix grading.

    Parameters
    ----------
    spec : str
        ``ct<D>`` (packed from the phase map) or ``rnd<D>s<seed>`` (random mesostructure).
    grading : list of dict
        Sieve classes (``d_min_mm, d_max_mm, percent``): the matrix grading of a CT packing,
        the whole grading of a random one.
    diameter : float
        Disc diameter in mm.
    phases, output : path-like
        Phase map (CT only) and the specimen file to write.
    """
    from ctdem.cli import main

    output = Path(output)
    work = output.with_suffix("")
    cfg = _base_config()
    if spec.startswith("ct"):
        cfg["pack"]["matrix_grading"] = grading
        cfg_path = _write_config(work / "config.yaml", cfg)
        asm = work / "assembly.h5"
        args = ["pack", str(phases), "-o", str(asm), "--config", str(cfg_path)]
    else:
        seed = int(spec.split("s")[-1])
        cfg["pack"]["random"] = {"grading": grading}
        cfg_path = _write_config(work / "config.yaml", cfg)
        asm = work / "assembly.h5"
        args = ["pack", "--random", "--diameter-mm", str(diameter), "--seed", str(seed),
                "-o", str(asm), "--config", str(cfg_path)]
    if main(args) != 0:
        raise RuntimeError(f"pack failed: {args}")
    args = ["cut", str(asm), "--diameter-mm", str(diameter), "-o", str(output),
            "--config", str(cfg_path)]
    if main(args) != 0:
        raise RuntimeError(f"cut failed: {args}")


def setting_dem(study, setting):
    """The dem keys of one setting: base_dem, then the setting's own."""
    return {**study["base_dem"], **study["settings"][setting]["dem"]}


def run_setting(specimen, setting, dem, sim, metrics):
    """``ctdem simulate`` + ``ctdem analyze`` of one setting (config/config.yaml + ``dem``)."""
    from ctdem.analysis import analyze_file
    from ctdem.config import load_config
    from ctdem.dem.run import simulate

    from ctdem.errors import InputError

    sim = Path(sim)
    cfg = _base_config()
    cfg["dem"] = {**cfg.get("dem", {}), **dem}
    cfg_path = _write_config(sim.with_name("config.yaml"), cfg)
    try:
        simulate(specimen, sim, cfg_path)
    except InputError as exc:
        # a setting the solver stops (energy residual, instability) is a result of the study:
        # recorded as failed, never a preset
        log.error("setting %s failed: %s", setting, exc)
        with h5py.File(sim, "w") as h5:
            h5.attrs["failed"] = str(exc)
        Path(metrics).write_text(json.dumps({"failed": str(exc)}))
        return
    analyze_file(sim, metrics, load_config(cfg_path))


def _row(study, spec, setting, out):
    run = Path(out) / "runs" / spec / setting
    with open(run / "metrics.json") as fh:
        m = json.load(fh)
    with h5py.File(run / "sim.h5") as h5:
        attrs = dict(h5.attrs)
    s = study["settings"][setting]
    failed = m.get("failed", "")
    if failed:
        nan = math.nan
        m = {"particles": 0, **{key: nan for key in METRICS.values()},
             "energy_residual_peak": nan}
        attrs = {"dt": nan, "particle_steps": 0, "wall_s": nan, "quasi_static": False,
                 "inertial_number": nan}
    dem = {**study["base_dem"], **s["dem"]}
    row = {"setting": setting, "knob": s["knob"], "value": s["value"], "specimen": spec,
           "kind": "ct" if spec.startswith("ct") else "random",
           "seed": int(spec.split("s")[-1]) if not spec.startswith("ct") else 0,
           "particles": m["particles"], "velocity_m_s": dem["velocity_m_s"],
           "dt_safety": dem["dt_safety"], "damping": dem["damping"],
           "d_min_mm": _dmin(study, spec, s.get("variant", "default")),
           "dt_s": float(attrs["dt"]), "steps": int(attrs["particle_steps"]) // max(m["particles"], 1),
           "wall_s": float(attrs["wall_s"]), "particle_steps": int(attrs["particle_steps"]),
           "particle_steps_per_s": (float(attrs["particle_steps"]) / float(attrs["wall_s"])
                                    if not failed else math.nan),
           "quasi_static": bool(attrs.get("quasi_static", True)),
           "inertial_number": float(attrs.get("inertial_number", math.nan)),
           "selectable": "variant" not in s and not failed, "failed": failed,
           "dem": json.dumps({k: dem[k] for k in KNOBS if k in dem}, sort_keys=True)}
    for name, key in METRICS.items():
        row[name] = float(m[key]) if m.get(key) is not None else math.nan
    row["energy_residual"] = abs(float(m.get("energy_residual_peak", math.nan)))
    return row


def _dmin(study, spec, variant):
    grading = study["ct" if spec.startswith("ct") else "random"]["variants"][variant]
    return min(g["d_min_mm"] for g in grading)


def build_table(study, specimens, settings, out):
    """Rows of the trade table with errors against each specimen's reference run."""
    rows = [_row(study, spec, setting, out) for spec in specimens for setting in settings]
    ref = {r["specimen"]: r for r in rows if r["setting"] == study["reference"]}
    for r in rows:
        base = ref[r["specimen"]]
        # cost: particle-steps (deterministic; the wall time of the shared VM varies with
        # its load by 2x and more, so it is reported but not used to rank)
        r["speedup"] = base["particle_steps"] / r["particle_steps"] if r["particle_steps"] \
            else math.nan
        r["speedup_wall"] = base["wall_s"] / r["wall_s"]
        for name in METRICS:
            b = base[name]
            r[f"err_{name}"] = (r[name] - b) / abs(b) if b and math.isfinite(b) else math.nan
    return rows


def summarise(rows, study):
    """One row per setting: mean cost, largest |error| per metric over the specimens."""
    import pandas as pd

    frame = pd.DataFrame(rows)
    out = []
    ref_rnd = frame[(frame.setting == study["reference"]) & (frame.kind == "random")]
    scatter = float(ref_rnd.sigma_max.std(ddof=1) / ref_rnd.sigma_max.mean()) \
        if len(ref_rnd) > 1 else math.nan
    for setting, g in frame.groupby("setting", sort=False):
        rec = {"setting": setting, "knob": g.knob.iloc[0], "value": g.value.iloc[0],
               "wall_s_ct": float(g[g.kind == "ct"].wall_s.mean()),
               "wall_s_random": float(g[g.kind == "random"].wall_s.mean()),
               "speedup": float(g.speedup.mean()),
               "speedup_wall": float(g.speedup_wall.mean()),
               "particle_steps_per_s": float(g.particle_steps_per_s.mean()),
               "quasi_static": bool(g.quasi_static.all()),
               "failed_runs": int((g.failed.fillna("") != "").sum())}
        for name in METRICS:
            rec[f"max_abs_err_{name}"] = float(g[f"err_{name}"].abs().max())
            for kind in ("ct", "random"):
                rec[f"max_abs_err_{name}_{kind}"] = float(
                    g[g.kind == kind][f"err_{name}"].abs().max())
            rec[f"mean_err_{name}_random"] = float(g[g.kind == "random"][f"err_{name}"].mean())
        rec["max_energy_residual"] = float(g.energy_residual.max())
        for kind in ("ct", "random"):
            rec[f"max_energy_residual_{kind}"] = float(g[g.kind == kind].energy_residual.max())
        rec["seed_scatter_sigma_max"] = scatter
        out.append(rec)
    return pd.DataFrame(out)


def pareto_figure(summary, metric, path, reference="reference"):
    """Error in ``metric`` against wall time, one point per setting and specimen kind.

    CT D25 (circles) and the random D40 discs (squares: mean wall time, largest error over
    the seeds); the dashed lines are the Pareto fronts of each kind. The reference itself
    (error 0 by definition) is left out; its wall time is in the title.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    base = "max_energy_residual" if metric == "energy_residual" else f"max_abs_err_{metric}"
    ref = summary[summary.setting == reference]
    data = summary[summary.setting != reference]
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for kind, marker, label in (("ct", "o", "CT D25"), ("random", "s", "random D40, 3 seeds")):
        wall = data[f"wall_s_{kind}"].values
        err = 100 * data[f"{base}_{kind}"].values
        ok = np.isfinite(wall) & np.isfinite(err) & (err > 0)
        ax.scatter(wall[ok], err[ok], marker=marker, alpha=0.6, label=label)
        for w, e, name in zip(wall[ok], err[ok], data.setting.values[ok]):
            ax.annotate(name, (w, e), fontsize=6, xytext=(3, 2), textcoords="offset points")
        order = np.argsort(wall[ok])
        best, fx, fy = math.inf, [], []
        for w, e in zip(wall[ok][order], err[ok][order]):
            if e < best:
                best = e
                fx.append(w)
                fy.append(e)
        ax.plot(fx, fy, "--", lw=1, color="C0" if kind == "ct" else "C1")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time per run (s, 1 thread, shared 2-core VM)")
    ax.set_ylabel(("|energy residual| at the peak / W" if metric == "energy_residual"
                   else f"|error| in {metric} vs reference") + " (%)")
    if len(ref):
        ax.set_title(f"{metric}: reference run {float(ref.wall_s_ct.iloc[0]):.0f} s (CT), "
                     f"{float(ref.wall_s_random.iloc[0]):.0f} s (random)", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)
    plt.close(fig)


def finish(study, specimens, settings, out, outputs):
    """Table, summary, one Pareto figure per metric, and the presets chosen from the table."""
    import pandas as pd

    from ctdem.dem.presets import select_presets, write_presets

    rows = build_table(study, specimens, settings, out)
    pd.DataFrame(rows).to_csv(outputs.table, index=False)
    summary = summarise(rows, study)
    summary.to_csv(outputs.summary, index=False)
    for path in outputs.figures:
        metric = Path(path).stem[len("pareto_"):]
        pareto_figure(summary, metric, path)
    compact = compact_table(summary)
    compact.to_csv(Path(outputs.table).with_name("speed_accuracy.csv"), index=False)
    kinds = tuple(study.get("preset_criterion_kinds", ["ct", "random"]))
    chosen = select_presets([{**r, "dem": json.loads(r["dem"])} for r in rows
                             if r["kind"] in kinds])
    write_presets(chosen, outputs.table, outputs.presets)
    Path(outputs.table).with_name("trade.md").write_text(markdown(summary, rows, chosen, study))
    log.info("presets: %s", {k: v for k, v in chosen.items()})


def compact_table(summary):
    """The report's page: one line per setting, cost and errors in percent."""
    import pandas as pd

    out = pd.DataFrame({"setting": summary.setting, "knob": summary.knob,
                        "wall_ct_s": summary.wall_s_ct.round(1),
                        "wall_random_s": summary.wall_s_random.round(1),
                        "speedup": summary.speedup.round(2)})
    for name, short in (("sigma_max", "sigma"), ("v_over_D_peak", "vD"), ("alpha", "alpha"),
                        ("fpz_width", "fpz"), ("broken_bonds_peak", "broken")):
        out[f"err_{short}_pct"] = (100 * summary[f"max_abs_err_{name}"]).round(2)
    out["residual_pct"] = (100 * summary.max_energy_residual).round(3)
    out["failed_runs"] = summary.failed_runs
    return out


#: the D = 150 mm extrapolation: particles ~ D^2, steps ~ D at a fixed rate in m/s
D150_MM = 150.0


def markdown(summary, rows, chosen, study):
    """BENCHMARKS.md / README.md tables of the study, from the measured values only."""
    import pandas as pd

    frame = pd.DataFrame(rows)
    ct = frame[frame.kind == "ct"]
    d_ct = study["ct"]["diameter_mm"]
    rate = float(frame.particle_steps_per_s.median())
    lines = ["| setting | knob | wall CT D25 (s) | wall random D40, mean of seeds (s) | "
             "speed-up (particle-steps) | speed-up (wall) | particle-steps/s | err sigma_max CT | "
             "max err sigma_max random | max err v/D | max err alpha | "
             "max err FPZ | max err broken@peak | max energy residual | quasi-static | "
             "runs stopped by the solver |",
             "|" + "---|" * 16]
    for _, r in summary.iterrows():
        lines.append(
            f"| {r.setting} | {r.knob} | {r.wall_s_ct:.1f} | {r.wall_s_random:.1f} | "
            f"{r.speedup:.2f} | {r.speedup_wall:.2f} | {r.particle_steps_per_s:.3g} | "
            f"{100 * r.max_abs_err_sigma_max_ct:.2f} % | {100 * r.max_abs_err_sigma_max_random:.2f} % | "
            f"{100 * r.max_abs_err_v_over_D_peak:.2f} % | "
            f"{100 * r.max_abs_err_alpha:.1f} % | {100 * r.max_abs_err_fpz_width:.1f} % | "
            f"{100 * r.max_abs_err_broken_bonds_peak:.1f} % | "
            f"{100 * r.max_energy_residual:.3f} % | {'yes' if r.quasi_static else 'no'} | "
            f"{r.failed_runs} |")
    lines += ["", f"Scatter of the reference sigma_max between the random seeds (std/mean): "
              f"{100 * summary.seed_scatter_sigma_max.iloc[0]:.2f} %.", "",
              f"Presets chosen on the specimens of kind {', '.join(study.get('preset_criterion_kinds', ['ct', 'random']))}; "
              f"D = {D150_MM:g} mm: particle-steps x (150/25)^3 at the median throughput "
              f"{rate:.3g} particle-steps/s (an extrapolation, not a run).", "",
              "| preset | setting | dem keys | max err sigma_max | speed-up vs reference | "
              f"wall CT D25 (s) | extrapolated wall D = {D150_MM:g} mm (s) |", "|" + "---|" * 7]
    for name in ("accurate", "balanced", "fast"):
        c = chosen[name]
        w = ct[ct.setting == c["setting"]]
        wall = float(w.wall_s.mean()) if len(w) else math.nan
        # particles ~ D^2 and steps ~ D at the same rate in m/s: particle-steps ~ D^3, at
        # the median throughput of all runs (one thread)
        wall150 = float(w.particle_steps.mean()) * (D150_MM / d_ct) ** 3 / rate
        lines.append(f"| {name} | {c['setting']} | `{json.dumps(c['dem'], sort_keys=True)}` | "
                     f"{100 * c['max_err_sigma_max']:.2f} % | {c['speedup']:.2f} | {wall:.1f} | "
                     f"{wall150:.3g} |")
    lines += ["", "fast costs a tenth of accurate or less: "
              f"{'yes' if chosen['fast_meets_tenth'] else 'no'} "
              f"(speed-ups {chosen['fast']['speedup']:.2f} and {chosen['accurate']['speedup']:.2f})."]
    return "\n".join(lines) + "\n"
