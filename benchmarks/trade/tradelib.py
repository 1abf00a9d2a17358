"""The speed/accuracy trade study: specimens, one run per setting, table, figures, presets.

Used by the rules of benchmarks/trade/Snakefile (thin scripts in scripts/). Every run is the
same call as ``ctdem pack/cut/simulate/analyze`` with a configuration written beside its
output (``config.yaml``), so any row of the table can be re-run by hand.
"""

from __future__ import annotations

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
#: the specimen kinds: discs of the sample's CT slice and of the random mesostructure
KINDS = ("ct", "random")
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


def _seed(spec):
    """The packing seed of specimen ``ct<D>s<seed>`` or ``rnd<D>s<seed>``."""
    return int(spec.split("s")[-1])


def make_specimen(spec, variant, diameter, phases, output):
    """Pack and cut specimen ``spec`` (``ct<D>s<seed>`` or ``rnd<D>s<seed>``) in a variant.

    Parameters
    ----------
    spec : str
        ``ct<D>s<seed>`` (packed from the phase map) or ``rnd<D>s<seed>`` (random
        mesostructure); the seed is the packing's.
    variant : dict
        ``grading``: sieve classes (``d_min_mm, d_max_mm, percent``), the matrix grading of
        a CT packing, the whole grading of a random one; ``graded`` (optional): the
        ``pack.graded`` keys (graded resolution: the grading only in a central band).
    diameter : float
        Disc diameter in mm.
    phases, output : path-like
        Phase map (CT only) and the specimen file to write.
    """
    from ctdem.cli import main

    output = Path(output)
    work = output.with_suffix("")
    cfg = _base_config()
    seed = _seed(spec)
    if variant.get("graded"):
        cfg["pack"]["graded"] = dict(variant["graded"])
    asm = work / "assembly.h5"
    if spec.startswith("ct"):
        cfg["pack"]["matrix_grading"] = variant["grading"]
        args = ["pack", str(phases)]
    else:
        cfg["pack"]["random"] = {"grading": variant["grading"]}
        args = ["pack", "--random", "--diameter-mm", str(diameter)]
    cfg_path = _write_config(work / "config.yaml", cfg)
    args += ["--seed", str(seed), "-o", str(asm), "--config", str(cfg_path)]
    if main(args) != 0:
        raise RuntimeError(f"pack failed: {args}")
    args = ["cut", str(asm), "--diameter-mm", str(diameter), "-o", str(output),
            "--config", str(cfg_path)]
    if main(args) != 0:
        raise RuntimeError(f"cut failed: {args}")


def setting_dem(study, setting):
    """The dem keys of one setting: base_dem, then the setting's own."""
    return {**study["base_dem"], **study["settings"][setting]["dem"]}


def _kind(spec):
    return "ct" if spec.startswith("ct") else "random"


def _spec_name(study, kind, seed):
    return f"{'ct' if kind == 'ct' else 'rnd'}{study[kind]['diameter_mm']:g}s{seed}"


def extra_seeds(study, kind):
    """The further seeds of ``kind`` on which only the preset candidates run, once each
    (``candidate_extra_seeds``: that many seeds after the kind's own)."""
    count = int((study.get("candidate_extra_seeds") or {}).get(kind, 0))
    if not count:
        return []
    first = max(study[kind]["seeds"]) + 1
    return list(range(first, first + count))


def _replicated(study):
    """The settings with round-off replicates (``round_off_replicates.settings``; none
    without a replicate design): the preset candidates."""
    return (study.get("round_off_replicates") or {}).get("settings", [])


def study_runs(study):
    """Every (specimen, setting) of the study: each setting on each of a kind's own seeds,
    then the candidates (:func:`_replicated`) on its extra seeds."""
    candidates = _replicated(study)
    pairs = []
    for kind in KINDS:
        pairs += [(_spec_name(study, kind, seed), setting)
                  for seed in study[kind]["seeds"] for setting in study["settings"]]
        pairs += [(_spec_name(study, kind, seed), setting)
                  for seed in extra_seeds(study, kind) for setting in candidates]
    return pairs


def replicate_count(study, spec, setting):
    """How many runs (round-off replicates) ``setting`` has on specimen ``spec``: one on
    the extra seeds, which stand in for replicates."""
    if setting not in _replicated(study) or _seed(spec) in extra_seeds(study, _kind(spec)):
        return 1
    return int(study["round_off_replicates"]["count"][_kind(spec)])


def _candidate(study, setting):
    """Whether ``setting`` may become a preset: with round-off replicates in the study, only
    the settings that have them (one run per specimen is one draw of a chaotic peak, and the
    cheapest of many such draws within a tolerance is the luckiest, not the best)."""
    return not study.get("round_off_replicates") or setting in _replicated(study)


def replicate_dem(study, setting, k):
    """The dem keys of round-off replicate ``k`` of ``setting``: dt_safety x (1 + k step).

    Replicate 0 is the setting itself; the others change dt by a few parts in 1e9, far
    below any physical effect, and so draw the chaotic peak again.
    """
    dem = setting_dem(study, setting)
    step = float(study["round_off_replicates"]["relative_dt_step"])
    return {**dem, "dt_safety": dem["dt_safety"] * (1.0 + k * step)}


def replicate_runs(study, out, spec, setting):
    """Run folders of ``setting`` on ``spec``: the setting's own, then ``r1``, ``r2``, ..."""
    run = f"{out}/runs/{spec}/{setting}"
    return [run] + [f"{run}/r{k}" for k in range(1, replicate_count(study, spec, setting))]


def run_setting(specimen, setting, dem, sim, metrics):
    """``ctdem simulate`` + ``ctdem analyze`` of one setting (config/config.yaml + ``dem``)."""
    import ctdem.analysis
    from ctdem.config import load_config
    from ctdem.dem import run
    from ctdem.errors import InputError

    sim = Path(sim)
    cfg = _base_config()
    cfg["dem"] = {**cfg.get("dem", {}), **dem}
    cfg_path = _write_config(sim.with_name("config.yaml"), cfg)
    try:
        run(specimen, sim, load_config(cfg_path))
    except InputError as exc:
        # a setting the solver stops (energy residual, instability) is a result of the study:
        # recorded as failed, never a preset
        log.error("setting %s failed: %s", setting, exc)
        with h5py.File(sim, "w") as h5:
            h5.attrs["failed"] = str(exc)
        Path(metrics).write_text(json.dumps({"failed": str(exc)}))
        return
    ctdem.analysis.run(sim, metrics, load_config(cfg_path))


def _run_row(study, spec, setting, run):
    run = Path(run)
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
           "kind": _kind(spec),
           "seed": _seed(spec),
           "particles": m["particles"], "velocity_m_s": dem["velocity_m_s"],
           "dt_safety": dem["dt_safety"], "damping": dem["damping"],
           "d_min_mm": _dmin(study, spec, s.get("variant", "default")),
           "dt_s": float(attrs["dt"]), "steps": int(attrs["particle_steps"]) // max(m["particles"], 1),
           "wall_s": float(attrs["wall_s"]), "particle_steps": int(attrs["particle_steps"]),
           "particle_steps_per_s": (float(attrs["particle_steps"]) / float(attrs["wall_s"])
                                    if not failed else math.nan),
           "quasi_static": bool(attrs.get("quasi_static", True)),
           "inertial_number": float(attrs.get("inertial_number", math.nan)),
           "selectable": s.get("selectable", "variant" not in s) and not failed,
           "failed": failed,
           "dem": json.dumps({k: dem[k] for k in (*KNOBS, *s["dem"]) if k in dem},
                             sort_keys=True)}
    for name, key in METRICS.items():
        row[name] = float(m[key]) if m.get(key) is not None else math.nan
    row["energy_residual"] = abs(float(m.get("energy_residual_peak", math.nan)))
    return row


#: columns of a specimen's row averaged over its round-off replicates (the rest are the
#: first replicate's: the same on all, or the worst of them below)
_AVERAGED = ("dt_s", "steps", "wall_s", "particle_steps", "particle_steps_per_s",
             "inertial_number", *METRICS)


def _row(study, spec, setting, out):
    """One setting on one specimen: the mean over its round-off replicates.

    ``round_off_replicates`` is their number and ``sigma_max_replicate_sd`` the sd of
    sigma_max between them over their mean (0 for one run); ``quasi_static`` holds when it
    holds on every replicate, ``failed`` names the first that failed, and the energy
    residual is the largest.  ``selectable`` (a preset candidate) needs a pure dem setting
    that did not fail and, where the study has round-off replicates, is one of their settings.
    """
    runs = [_run_row(study, spec, setting, run)
            for run in replicate_runs(study, out, spec, setting)]
    row = dict(runs[0])
    for col in _AVERAGED:
        values = [r[col] for r in runs if math.isfinite(r[col])]
        row[col] = float(np.mean(values)) if values else math.nan
    row["steps"] = int(round(row["steps"])) if math.isfinite(row["steps"]) else 0
    row["particle_steps"] = int(round(row["particle_steps"])) \
        if math.isfinite(row["particle_steps"]) else 0
    row["energy_residual"] = max((r["energy_residual"] for r in runs), default=math.nan)
    row["quasi_static"] = all(r["quasi_static"] for r in runs)
    row["failed"] = next((r["failed"] for r in runs if r["failed"]), "")
    row["selectable"] = row["selectable"] and not row["failed"] and _candidate(study, setting)
    sig = np.asarray([r["sigma_max"] for r in runs], float)
    row["round_off_replicates"] = len(runs)
    row["sigma_max_replicate_sd"] = (float(sig.std(ddof=1) / sig.mean())
                                     if len(runs) > 1 and np.all(np.isfinite(sig)) else 0.0)
    return row


def _dmin(study, spec, variant):
    grading = study[_kind(spec)]["variants"][variant]["grading"]
    return min(g["d_min_mm"] for g in grading)


def build_table(study, out):
    """Rows of the trade table (:func:`study_runs`) with errors against each specimen's
    reference run."""
    rows = [_row(study, spec, setting, out) for spec, setting in study_runs(study)]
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


def _mean_se(values):
    """Mean and standard error (sd / sqrt(n), 0 for one value) of the finite values."""
    v = np.asarray([x for x in values if math.isfinite(x)], float)
    if v.size == 0:
        return math.nan, math.nan
    se = float(v.std(ddof=1) / math.sqrt(v.size)) if v.size > 1 else 0.0
    return float(v.mean()), se


def summarise(rows, study):
    """One row per setting: mean cost; per metric and specimen kind the mean signed error
    over the seeds, its standard error, the bound ``|mean| + se`` and the largest |error|."""
    import pandas as pd

    frame = pd.DataFrame(rows)
    out = []
    scatter = {}
    for kind in KINDS:
        ref = frame[(frame.setting == study["reference"]) & (frame.kind == kind)]
        scatter[kind] = float(ref.sigma_max.std(ddof=1) / ref.sigma_max.mean()) \
            if len(ref) > 1 else math.nan
    for setting, g in frame.groupby("setting", sort=False):
        rec = {"setting": setting, "knob": g.knob.iloc[0], "value": g.value.iloc[0],
               "speedup": float(g.speedup.mean()),
               "speedup_wall": float(g.speedup_wall.mean()),
               "particle_steps_per_s": float(g.particle_steps_per_s.mean()),
               "quasi_static": bool(g.quasi_static.all()),
               "failed_runs": int((g.failed.fillna("") != "").sum())}
        for kind in KINDS:
            k = g[g.kind == kind]
            rec[f"wall_s_{kind}"] = float(k.wall_s.mean())
            rec[f"particles_{kind}"] = float(k.particles.mean())
            rec[f"max_energy_residual_{kind}"] = float(k.energy_residual.max())
            rec[f"seed_scatter_sigma_max_{kind}"] = scatter[kind]
            rec[f"seeds_{kind}"] = len(k)
            rec[f"runs_{kind}"] = int(k.round_off_replicates.sum()) if len(k) else 0
            rec[f"round_off_replicates_{kind}"] = int(k.round_off_replicates.max()) \
                if len(k) else 0
            # one run's round-off scatter within a specimen, pooled over the seeds that
            # have replicates (RMS)
            replicated = k[k.round_off_replicates > 1]
            rec[f"round_off_sd_sigma_max_{kind}"] = (
                float(np.sqrt(np.mean(replicated.sigma_max_replicate_sd ** 2)))
                if len(replicated) else math.nan)
            # the sd of one seed's sigma_max error over the own seeds (each the mean of its
            # replicates against the reference's mean) and over the extra seeds (one run
            # against one): how far the replicates narrow a seed's error
            single = k[k.seed.isin(extra_seeds(study, kind))]
            for part, part_rows in (("replicated", replicated), ("single", single)):
                rec[f"seed_sd_err_sigma_max_{part}_{kind}"] = (
                    float(part_rows.err_sigma_max.std(ddof=1)) if len(part_rows) > 1
                    else math.nan)
        for name in METRICS:
            rec[f"max_abs_err_{name}"] = float(g[f"err_{name}"].abs().max())
            bound = 0.0
            for kind in KINDS:
                errs = g[g.kind == kind][f"err_{name}"]
                mean, se = _mean_se(errs)
                rec[f"mean_err_{name}_{kind}"] = mean
                rec[f"se_err_{name}_{kind}"] = se
                rec[f"max_abs_err_{name}_{kind}"] = float(errs.abs().max())
                bound = max(bound, abs(mean) + se) if math.isfinite(mean) else math.nan
            rec[f"bound_err_{name}"] = bound
        rec["max_energy_residual"] = float(g.energy_residual.max())
        out.append(rec)
    return pd.DataFrame(out)


def _kind_label(study, kind):
    spec = study[kind]
    extra = len(extra_seeds(study, kind))
    return (f"{'CT' if kind == 'ct' else 'random'} D{spec['diameter_mm']:g}, "
            f"{len(spec['seeds'])} seeds" + (f" (+{extra} for the candidates)" if extra else ""))


def pareto_figure(summary, metric, path, study):
    """Error in ``metric`` against wall time, one point per setting and specimen kind.

    Each point is a setting on the discs of one kind: mean wall time over the seeds, and
    ``|mean error| + standard error`` over the seeds (each specimen's mean over its round-off
    replicates, or its one run on a candidate's extra seed, against the reference's on the
    same specimen); the dashed lines are the
    Pareto fronts of each kind.  The reference itself (error 0 by definition) is left out;
    its wall time is in the title.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker  # noqa: F401  (matplotlib.ticker.* below)

    reference = study["reference"]
    ref = summary[summary.setting == reference]
    data = summary[summary.setting != reference]
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    for kind, marker in (("ct", "o"), ("random", "s")):
        wall = data[f"wall_s_{kind}"].values
        if metric == "energy_residual":
            err = 100 * data[f"max_energy_residual_{kind}"].values
        else:
            err = 100 * (data[f"mean_err_{metric}_{kind}"].abs().values
                         + data[f"se_err_{metric}_{kind}"].values)
        ok = np.isfinite(wall) & np.isfinite(err) & (err > 0)
        ax.scatter(wall[ok], err[ok], marker=marker, alpha=0.6, label=_kind_label(study, kind))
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
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(matplotlib.ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
        axis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        axis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("mean wall time per run (s, 1 thread, shared 2-core VM)")
    ax.set_ylabel(("largest |energy residual| at the peak / W" if metric == "energy_residual"
                   else f"|mean error| + s.e. in {metric} vs reference") + " (%)")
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


def reference_bias(rows, study):
    """Per kind, the reference's error in sigma_max against the quasi-static limit, fitted
    over the settings of ``study["rate_ladder"]`` (:func:`ctdem.dem.rate_limit.reference_rate_bias`;
    each setting's per-seed errors against the reference, the seed's mean over its
    replicates). ``{}`` when the study names no ladder."""
    from ctdem.dem.rate_limit import reference_rate_bias

    ladder = study.get("rate_ladder") or []
    if not ladder:
        return {}
    ref_rate = setting_dem(study, study["reference"])["velocity_m_s"]
    out = {}
    for kind in KINDS:
        rates, errors = [], []
        for setting in ladder:
            runs = [r for r in rows if r["setting"] == setting and r["kind"] == kind]
            rates.append(setting_dem(study, setting)["velocity_m_s"])
            errors.append({r["seed"]: r["err_sigma_max"] for r in runs
                           if math.isfinite(r["err_sigma_max"])})
        out[kind] = {"settings": list(ladder), **reference_rate_bias(rates, errors, ref_rate)}
    return out


def finish(study, out, outputs):
    """Table, summary, one Pareto figure per metric, and the presets chosen from the table."""
    import pandas as pd

    from ctdem.dem.presets import select_presets, write_presets

    rows = build_table(study, out)
    pd.DataFrame(rows).to_csv(outputs.table, index=False)
    summary = summarise(rows, study)
    summary.to_csv(outputs.summary, index=False)
    for path in outputs.figures:
        metric = Path(path).stem[len("pareto_"):]
        pareto_figure(summary, metric, path, study)
    compact = compact_table(summary)
    compact.to_csv(Path(outputs.table).with_name("speed_accuracy.csv"), index=False)
    kinds = list(study.get("preset_criterion_kinds", ["ct", "random"]))
    bias = reference_bias(rows, study)
    chosen = select_presets([{**r, "dem": json.loads(r["dem"])} for r in rows], kinds=kinds,
                            reference_bias=bias)
    write_presets(chosen, outputs.table, outputs.presets)
    Path(outputs.table).with_name("trade.md").write_text(markdown(summary, rows, chosen, study))
    log.info("presets: %s", {k: v for k, v in chosen.items()})


def compact_table(summary):
    """The report's page: one line per setting, cost and sigma_max errors in percent.

    sigma_max: mean signed error over the seeds and its standard error, per specimen kind
    (``seeds_*``: the specimens each error is averaged over, ``runs_*``: the runs on them,
    round-off replicates included); the other metrics are in trade_summary.csv.
    """
    import pandas as pd

    out = pd.DataFrame({"setting": summary.setting,
                        "n_ct": summary.particles_ct.round(0).astype(int),
                        "wall_ct_s": summary.wall_s_ct.round(1),
                        "wall_rnd_s": summary.wall_s_random.round(1),
                        "speedup": summary.speedup.round(1),
                        "seeds_ct": summary.seeds_ct, "runs_ct": summary.runs_ct,
                        "seeds_rnd": summary.seeds_random, "runs_rnd": summary.runs_random})
    for kind, short in (("ct", "ct"), ("random", "rnd")):
        out[f"sig_{short}_pct"] = (100 * summary[f"mean_err_sigma_max_{kind}"]).round(1)
        out[f"se_{short}_pct"] = (100 * summary[f"se_err_sigma_max_{kind}"]).round(1)
    out["resid_pct"] = (100 * summary.max_energy_residual).round(2)
    out["failed"] = summary.failed_runs
    return out


#: the D = 150 mm extrapolation: particles ~ D^2, steps ~ D at a fixed rate in m/s
D150_MM = 150.0


def _pm(rec, name, kind):
    mean, se = rec[f"mean_err_{name}_{kind}"], rec[f"se_err_{name}_{kind}"]
    return f"{100 * mean:+.1f} ± {100 * se:.1f} %" if math.isfinite(mean) else "n/a"


def _pct(value):
    return f"{100 * value:.1f} %" if math.isfinite(value) else "-"


def _replicate_worth(summary, study):
    """Lines of the table: per candidate and kind, the sd of one seed's sigma_max error
    with the replicates (own seeds) and with one run (extra seeds), and the variance ratio
    (the replicate count if the replicates were independent draws)."""
    if not any(extra_seeds(study, kind) for kind in KINDS):
        return []
    count = study["round_off_replicates"]["count"]
    lines = ["What the round-off replicates buy: the sd over the seeds of one seed's sigma_max "
             "error with its replicates (own seeds, each the mean of its runs against the "
             "reference's mean) and with one run (extra seeds); the variance ratio would be "
             "the replicate count if the replicates were independent draws.", "",
             "| setting | CT: replicated / one run (ratio of variances; independent: "
             f"{count['ct']}) | random: replicated / one run (ratio; independent: "
             f"{count['random']}) |", "|---|---|---|"]
    for _, r in summary.iterrows():
        cells = []
        for kind in KINDS:
            rep = r[f"seed_sd_err_sigma_max_replicated_{kind}"]
            one = r[f"seed_sd_err_sigma_max_single_{kind}"]
            if not (math.isfinite(rep) and math.isfinite(one)) or rep == 0:
                cells = None
                break
            cells.append(f"{100 * rep:.1f} / {100 * one:.1f} % ({(one / rep) ** 2:.1f})")
        if cells:
            lines.append(f"| {r.setting} | {cells[0]} | {cells[1]} |")
    return lines + [""]


def _converged_lines(bias, study):
    """Lines of the table: the reference's error against the quasi-static limit per kind."""
    if not bias:
        return []
    ref = setting_dem(study, study["reference"])
    first = next(iter(bias.values()))
    lines = ["The converged value: sigma_max(v) = sigma_0 (1 + b (v / v_ref)^p), p >= 1, fitted "
             f"to the mean errors of the rate ladder ({', '.join(first['settings'])}; velocity "
             f"control, dt safety {study['base_dem']['dt_safety']:g}) against the reference "
             f"(v_ref = {ref['velocity_m_s']:g} m/s, dt safety {ref['dt_safety']:g}), weighted "
             "by their standard errors; b is the reference's error against the limit v -> 0, "
             "its s.e. the sd over a bootstrap of the seeds. The straight line (p = 1) beside it "
             "is the conservative check; its chi-square says whether the data allow it.", "",
             "| kind | seeds | b (reference against the limit) | 95th percentile of abs(b) | p | "
             "chi-square / dof | b at p = 1 | chi-square / dof at p = 1 |",
             "|---|---|---|---|---|---|---|---|"]
    for kind, b in bias.items():
        lines.append(f"| {kind} | {b['seeds']} | {100 * b['bias']:+.2f} ± {100 * b['se']:.2f} % | "
                     f"{100 * b['bias_p95']:.2f} % | {b['p']:.2f} | "
                     f"{b['chi2']:.2f} / {b['dof']} | "
                     f"{100 * b['linear_bias']:+.2f} ± {100 * b['linear_se']:.2f} % | "
                     f"{b['linear_chi2']:.2f} / {b['dof'] + 1} |")
    return lines + ["", "Every preset's error below is against this converged value: "
                    "(1 + error against the reference) (1 + b) - 1, with b's s.e. added in "
                    "quadrature.", ""]


def markdown(summary, rows, chosen, study):
    """BENCHMARKS.md / README.md tables of the study, from the measured values only."""
    import pandas as pd

    frame = pd.DataFrame(rows)
    ct = frame[frame.kind == "ct"]
    d_ct = study["ct"]["diameter_mm"]
    d_rnd = study["random"]["diameter_mm"]
    rate = float(frame.particle_steps_per_s.median())
    extra = {kind: len(extra_seeds(study, kind)) for kind in KINDS}
    lines = [f"Errors: mean signed error over the seeds ± its standard error, each specimen's "
             f"mean over its round-off replicates against the reference's mean on the same "
             f"specimen (CT D{d_ct:g}: {len(study['ct']['seeds'])} "
             f"packing seeds of the sample's phase map; random D{d_rnd:g}: "
             f"{len(study['random']['seeds'])} seeds; the preset candidates also on "
             f"{extra['ct']} and {extra['random']} further seeds, one run each); the other "
             "metrics as |mean| + s.e., the worse kind.", "",
             f"| setting | knob | seeds (runs) CT / random | particles CT / random | "
             f"wall CT D{d_ct:g} (s) | "
             f"wall random D{d_rnd:g} (s) | speed-up (particle-steps) | err sigma_max CT | "
             "err sigma_max random | round-off sd of one run CT / random | v/D | alpha | FPZ | "
             "broken@peak | max energy residual | quasi-static | runs stopped by the solver |",
             "|" + "---|" * 17]
    for _, r in summary.iterrows():
        lines.append(
            f"| {r.setting} | {r.knob} | {r.seeds_ct} ({r.runs_ct}) / "
            f"{r.seeds_random} ({r.runs_random}) | "
            f"{r.particles_ct:.0f} / {r.particles_random:.0f} | "
            f"{r.wall_s_ct:.1f} | {r.wall_s_random:.1f} | {r.speedup:.2f} | "
            f"{_pm(r, 'sigma_max', 'ct')} | {_pm(r, 'sigma_max', 'random')} | "
            f"{_pct(r.round_off_sd_sigma_max_ct)} / {_pct(r.round_off_sd_sigma_max_random)} | "
            f"{100 * r.bound_err_v_over_D_peak:.1f} % | {100 * r.bound_err_alpha:.1f} % | "
            f"{100 * r.bound_err_fpz_width:.1f} % | {100 * r.bound_err_broken_bonds_peak:.1f} % | "
            f"{100 * r.max_energy_residual:.3f} % | {'yes' if r.quasi_static else 'no'} | "
            f"{r.failed_runs} |")
    s0 = summary.iloc[0]
    kinds = study.get("preset_criterion_kinds", list(KINDS))
    lines += ["", "Scatter of the reference sigma_max between the seeds (std/mean): "
              f"CT {100 * s0.seed_scatter_sigma_max_ct:.2f} %, "
              f"random {100 * s0.seed_scatter_sigma_max_random:.2f} %.", ""]
    lines += _replicate_worth(summary, study)
    lines += _converged_lines(chosen.get("reference_bias"), study)
    against = ", against the converged value" if chosen.get("reference_bias") else ""
    lines += [f"Presets chosen on the specimens of kind {', '.join(kinds)}: each the cheapest "
              "setting that keeps its promise (|mean error| + s.e. of sigma_max within the "
              f"tolerance{against}, all runs quasi-static for accurate and balanced, at least 3x "
              "(balanced) or 10x (fast) cheaper than accurate's setting on the same kind) on "
              "every kind, else on the first kind it can; the kinds it does not keep it on are "
              "refused (`ctdem simulate --preset` exits 2 on such a disc); "
              f"D = {D150_MM:g} mm: particle-steps x (150/{d_ct:g})^3 at the median throughput "
              f"{rate:.3g} particle-steps/s (an extrapolation, not a run).", "",
              "| preset | setting | dem keys | error bound sigma_max (kinds kept) | "
              "mean error ± s.e. | speed-up vs reference | refuses | "
              f"wall CT D{d_ct:g} (s) | extrapolated wall D = {D150_MM:g} mm (s) |",
              "|" + "---|" * 9]
    for name in ("accurate", "balanced", "fast"):
        c = chosen[name]
        if c is None:
            lines.append(f"| {name} | none | - | no setting keeps the promise on any kind | "
                         "- | - | every disc | - | - |")
            continue
        w = ct[ct.setting == c["setting"]]
        wall = float(w.wall_s.mean()) if len(w) else math.nan
        # particles ~ D^2 and steps ~ D at the same rate in m/s: particle-steps ~ D^3, at
        # the median throughput of all runs (one thread)
        wall150 = float(w.particle_steps.mean()) * (D150_MM / d_ct) ** 3 / rate
        refused = "; ".join(f"{k} ({100 * c['kinds'][k]['err_bound']:.1f} %, "
                            f"{c['kinds'][k]['speedup']:.1f}x)" for k in c["refuses"]) or "-"
        lines.append(f"| {name} | {c['setting']} | `{json.dumps(c['dem'], sort_keys=True)}` | "
                     f"{100 * c['err_bound_sigma_max']:.2f} % | "
                     f"{100 * c['mean_err_sigma_max']:+.2f} ± {100 * c['se_err_sigma_max']:.2f} % | "
                     f"{c['speedup']:.2f} | {refused} | {wall:.1f} | {wall150:.3g} |")
    fast = chosen["fast"]
    lines += ["", "fast keeps its promise (10 % at a tenth of accurate's cost) on every kind: "
              f"{'yes' if chosen['fast_meets_tenth'] else 'no'}"
              + (f" (speed-up {fast['speedup']:.2f} against accurate's "
                 f"{chosen['accurate']['speedup']:.2f})." if fast else ".")]
    return "\n".join(lines) + "\n"
