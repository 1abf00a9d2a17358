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


def make_specimen(spec, variant, study, phases, output):
    """Pack and cut specimen ``spec`` (``ct25`` or ``rnd40s<seed>``) with grading ``variant``."""
    from ctdem.cli import main

    output = Path(output)
    work = output.with_suffix("")
    cfg = _base_config()
    if spec.startswith("ct"):
        cfg["pack"]["matrix_grading"] = study["ct"]["variants"][variant]
        cfg_path = _write_config(work / "config.yaml", cfg)
        asm = work / "assembly.h5"
        args = ["pack", str(phases), "-o", str(asm), "--config", str(cfg_path)]
        diameter = study["ct"]["diameter_mm"]
    else:
        seed = int(spec.split("s")[-1])
        diameter = study["random"]["diameter_mm"]
        cfg["pack"]["random"] = {"grading": study["random"]["variants"][variant]}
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


def setting_config(study, setting):
    """The configuration of one setting: config/config.yaml, base_dem, the setting's keys."""
    cfg = _base_config()
    cfg["dem"] = {**cfg.get("dem", {}), **study["base_dem"],
                  **study["settings"][setting]["dem"]}
    return cfg


def run_setting(specimen, setting, study, sim, metrics):
    """``ctdem simulate`` + ``ctdem analyze`` of one setting."""
    from ctdem.analysis import analyze_file
    from ctdem.config import load_config
    from ctdem.dem.run import simulate

    sim = Path(sim)
    cfg_path = _write_config(sim.with_name("config.yaml"), setting_config(study, setting))
    simulate(specimen, sim, cfg_path)
    analyze_file(sim, metrics, load_config(cfg_path))


def _row(study, spec, setting, out):
    run = Path(out) / "runs" / spec / setting
    with open(run / "metrics.json") as fh:
        m = json.load(fh)
    with h5py.File(run / "sim.h5") as h5:
        attrs = dict(h5.attrs)
    s = study["settings"][setting]
    dem = {**study["base_dem"], **s["dem"]}
    row = {"setting": setting, "knob": s["knob"], "value": s["value"], "specimen": spec,
           "kind": "ct" if spec.startswith("ct") else "random",
           "seed": int(spec.split("s")[-1]) if not spec.startswith("ct") else 0,
           "particles": m["particles"], "velocity_m_s": dem["velocity_m_s"],
           "dt_safety": dem["dt_safety"], "damping": dem["damping"],
           "d_min_mm": _dmin(study, spec, s.get("variant", "default")),
           "dt_s": float(attrs["dt"]), "steps": int(attrs["particle_steps"]) // max(m["particles"], 1),
           "wall_s": float(attrs["wall_s"]),
           "particle_steps_per_s": float(attrs["particle_steps"]) / float(attrs["wall_s"]),
           "quasi_static": bool(attrs.get("quasi_static", True)),
           "inertial_number": float(attrs.get("inertial_number", math.nan)),
           "selectable": "variant" not in s,
           "dem": json.dumps(s["dem"], sort_keys=True)}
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
        r["speedup"] = base["wall_s"] / r["wall_s"]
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
               "particle_steps_per_s": float(g.particle_steps_per_s.mean()),
               "quasi_static": bool(g.quasi_static.all())}
        for name in METRICS:
            rec[f"max_abs_err_{name}"] = float(g[f"err_{name}"].abs().max())
            rec[f"mean_err_{name}_random"] = float(g[g.kind == "random"][f"err_{name}"].mean())
        rec["max_energy_residual"] = float(g.energy_residual.max())
        rec["seed_scatter_sigma_max"] = scatter
        out.append(rec)
    return pd.DataFrame(out)


def pareto_figure(summary, metric, path):
    """Error in ``metric`` against wall time, one point per setting, the Pareto front drawn."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    col = "max_energy_residual" if metric == "energy_residual" else f"max_abs_err_{metric}"
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    wall = 0.25 * summary.wall_s_ct + 0.75 * summary.wall_s_random
    err = 100 * summary[col].clip(lower=1e-6)
    for kind, marker in (("wall_s_ct", "o"), ("wall_s_random", "s")):
        ax.scatter(summary[kind], err, marker=marker, alpha=0.5,
                   label="CT D25" if kind == "wall_s_ct" else "random D40 (mean of seeds)")
    order = np.argsort(wall.values)
    best, front = math.inf, []
    for i in order:
        if err.values[i] < best:
            best = err.values[i]
            front.append(i)
    ax.plot(wall.values[front], err.values[front], "k--", lw=1, label="Pareto front")
    for i, name in enumerate(summary.setting):
        ax.annotate(name, (wall.values[i], err.values[i]), fontsize=7, xytext=(3, 3),
                    textcoords="offset points")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time per run (s, 1 thread)")
    ax.set_ylabel(("|energy residual| at the peak / W" if metric == "energy_residual"
                   else f"largest |error| in {metric} vs reference") + " (%)")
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
    chosen = select_presets([{**r, "dem": json.loads(r["dem"])} for r in rows])
    write_presets(chosen, outputs.table, outputs.presets)
    log.info("presets: %s", {k: v for k, v in chosen.items()})
