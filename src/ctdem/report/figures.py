"""The figures of the report (:data:`FIGURES`) and those that plot curves: the paper's
Figs. 5, 7, 8, 9, 11, 13, 14, 15 (the maps, Figs. 6/16, 10 and 12, are in :mod:`.maps`).

Every figure function takes the :class:`~ctdem.report.inputs.ReportData` (its ``specs``:
metrics plus the simulation, if read; the size-effect fit; the measured strengths) and
returns a list of ``(name, figure, caption)``; :func:`ctdem.report.run` writes each as
``figures/<name>.png`` and as a page of the PDF, in the order of :data:`FIGURES`.  A new
figure is one such function and one entry of :data:`FIGURES`.  Energies are normalised as
in the paper, by ``0.25 pi D^2`` (J/m^2, for the out-of-plane length of the model); v/D in
percent.
"""

from __future__ import annotations

import math

import matplotlib.ticker
import numpy as np

from ctdem.analysis.energy import internal_total
from ctdem.report import maps
from ctdem.report.canvas import add_caption, colours, new_figure
from ctdem.report.statistics import CONFIDENCE, group_by, summarize

__all__ = ["FIGURES", "make_figures", "fig_sigma_vd", "fig_p_cmod", "fig_energy",
           "fig_energy_split", "fig_broken_bonds", "fig_coordination", "fig_crack_displacements",
           "fig_size_effect", "incomplete_label"]

ENERGY_LABELS = {"W": "W external work", "E": "E total internal",
                 "elastic_normal": "E_e(n) normal elastic",
                 "elastic_shear": "E_e(s) tangential elastic",
                 "friction": "D_p plastic (friction)", "kinetic": "E_k kinetic",
                 "damping": "D_n numerical damping", "removed": "E_rc removed contacts",
                 "untracked": "untracked (YADE-compatible re-contacts)"}


def _curve(spec):
    c = spec.metrics.get("curves") or {}
    return {k: np.asarray(v, dtype=float) for k, v in c.items()}


def fig_sigma_vd(report):
    """Fig. 5: nominal stress against v/D, every diameter."""
    specs = report.specs
    fig = new_figure()
    ax = fig.add_subplot()
    for spec, colour in zip(specs, colours(len(specs))):
        c = _curve(spec)
        if not c:
            continue
        ax.plot(100 * c["v_over_D"], c["sigma_MPa"], color=colour, label=spec.name)
        m = spec.metrics
        ax.plot(100 * m["v_over_D_peak"], m["sigma_max_MPa"], "o", color=colour, ms=5)
    ax.set_xlabel("normalised top displacement v/D [%]")
    ax.set_ylabel(r"nominal stress $\sigma = 2P/(\pi D L)$ [MPa]")
    ax.grid(alpha=0.3)
    ax.legend(title="specimen")
    ax.set_title("Splitting stress against v/D (paper Fig. 5)")
    caption = ("Nominal splitting stress sigma = 2P/(pi D L) against the normalised vertical "
               "displacement of the top loading body v/D, for every diameter D; dots mark the "
               "peak (sigma_max). A curve bending back to smaller v/D after the peak is a "
               "snap-back.")
    add_caption(fig, caption)
    return [("fig05_sigma_vD", fig, caption)]


def fig_p_cmod(report):
    """Fig. 14: force against CMOD, every diameter."""
    specs = report.specs
    fig = new_figure()
    ax = fig.add_subplot()
    for spec, colour in zip(specs, colours(len(specs))):
        c = _curve(spec)
        if c:
            ax.plot(1000 * c["cmod_mm"], c["P_N"], color=colour, label=spec.name)
    ax.set_xlabel(r"crack mouth opening displacement CMOD [$\mu$m]")
    ax.set_ylabel("vertical force P [N]")
    ax.grid(alpha=0.3)
    ax.legend(title="specimen")
    ax.set_title("Force against CMOD (paper Fig. 14)")
    caption = ("Vertical force P on the top loading body against the crack mouth opening "
               "displacement CMOD (the horizontal gauge at mid-height defined by the specimen), "
               "for every diameter D.")
    add_caption(fig, caption)
    return [("fig14_P_CMOD", fig, caption)]


def _ledger_lines(ax, ledger, vd, norm, with_w=True):
    def plot(key, values, **kw):
        ax.plot(vd, values / norm / 1e3, label=ENERGY_LABELS[key], **kw)
    if with_w and "W" in ledger:
        plot("W", ledger["W"], color="k", lw=2)
    plot("E", internal_total(ledger), color="0.4", lw=1.5, ls="--")
    styles = {"elastic_normal": "tab:blue", "elastic_shear": "tab:cyan", "friction": "tab:brown",
              "kinetic": "tab:olive", "damping": "tab:red"}
    for key, colour in styles.items():
        if key in ledger:
            plot(key, ledger[key], color=colour)
    removed = [ledger[k] for k in ("removed_tensile", "removed_shear") if k in ledger]
    if removed:
        plot("removed", np.sum(removed, axis=0), color="tab:purple")
    if "untracked" in ledger and np.any(ledger["untracked"] != 0):
        plot("untracked", ledger["untracked"], color="tab:pink", ls="-.")


def _norm(spec):
    D = spec.D_mm / 1e3
    return 0.25 * math.pi * D**2


def fig_energy(report):
    """Fig. 7: every energy term over v/D, one figure per specimen."""
    out = []
    for spec in report.specs:
        sim = spec.sim
        if sim is None or not sim.energy:
            continue
        vd = 100 * sim.series["v_top"] / sim.diameter_m
        fig = new_figure()
        ax = fig.add_subplot()
        _ledger_lines(ax, sim.energy, vd, _norm(spec))
        m = spec.metrics
        ax.axvline(100 * m["v_over_D_peak"], color="0.6", lw=0.8, ls=":")
        ax.set_xlabel("normalised top displacement v/D [%]")
        ax.set_ylabel(r"energy $E/(0.25\pi D^2)$ [kJ/m$^2$]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, ncol=2)
        ax.set_title(f"Energy ledger, {spec.name} (paper Fig. 7)")
        shares = m.get("energy_shares_peak") or {}
        pct = ", ".join(f"{k} {100 * shares[k]:.1f} %" for k in ("elastic", "damping", "removed")
                        if shares.get(k) is not None)
        caption = (f"Energy terms of the whole specimen {spec.label} normalised by 0.25 pi D^2, "
                   f"against v/D (dotted: peak). W = E + residual; E is the sum of the internal "
                   f"terms. Shares of W at the peak: {pct}; balance residual at the end "
                   f"{_pct(m.get('energy_residual_end'))}.")
        add_caption(fig, caption)
        out.append((f"fig07_energy_{spec.label}", fig, caption))
    return out


def _pct(value):
    return "n/a" if value is None or not math.isfinite(value) else f"{100 * value:.2f} %"


def fig_energy_split(report):
    """Fig. 8: energy in the fractured band and in the rest, one figure per specimen."""
    out = []
    for spec in report.specs:
        sim = spec.sim
        if sim is None or not sim.energy_band or not sim.energy_rest:
            continue
        vd = 100 * sim.series["v_top"] / sim.diameter_m
        norm = _norm(spec)
        fig = new_figure(width=11.0, height=5.0)
        axes = fig.subplots(1, 3, sharex=True)
        _ledger_lines(axes[0], sim.energy_band, vd, norm, with_w=False)
        _ledger_lines(axes[1], sim.energy_rest, vd, norm, with_w=False)
        for ledger, name, colour in ((sim.energy_band, "band (absorbed)", "tab:red"),
                                     (sim.energy_rest, "rest (released)", "tab:blue")):
            el = sum(ledger[k] for k in ("elastic_normal", "elastic_shear") if k in ledger)
            axes[2].plot(vd, np.asarray(el) / norm / 1e3, color=colour, label=name)
        titles = ["(a) fractured band", "(b) rest of the specimen", "(c) total elastic energy"]
        for ax, title in zip(axes, titles):
            ax.set_title(title, fontsize=10)
            ax.set_xlabel("v/D [%]")
            ax.grid(alpha=0.3)
            ax.axvline(100 * spec.metrics["v_over_D_peak"], color="0.6", lw=0.8, ls=":")
        axes[0].set_ylabel(r"energy $E/(0.25\pi D^2)$ [kJ/m$^2$]")
        axes[0].legend(fontsize=7)
        axes[2].legend(fontsize=8)
        fig.suptitle(f"Energy in the fractured band and the rest, {spec.name} (paper Fig. 8)")
        m = spec.metrics
        width = m.get("band_width_mm")
        ar_pk = (m.get("energy_absorbed_released_peak") or {}).get("ratio")
        ar_end = (m.get("energy_absorbed_released_end") or {}).get("ratio")
        caption = (f"Internal energy terms of {spec.label} in the fractured band |x| < "
                   f"{_num(width, '.1f')}/2 mm around the vertical centre line (absorbed) and "
                   f"in the rest of the specimen (released), normalised by 0.25 pi D^2, against "
                   f"v/D. Absorbed/released = {_num(ar_pk, '.2f')} at the peak and "
                   f"{_num(ar_end, '.2f')} at the end.")
        add_caption(fig, caption)
        out.append((f"fig08_energy_band_{spec.label}", fig, caption))
    return out


def _num(value, fmt):
    return "n/a" if value is None or not math.isfinite(float(value)) else format(float(value), fmt)


def fig_broken_bonds(report):
    """Fig. 9: broken bonds over v/D by kind and by mode."""
    specs = report.specs
    if all(spec.sim is None for spec in specs):
        return []
    fig = new_figure(width=10.0, height=5.0)
    axes = fig.subplots(1, 2, sharey=True)
    for spec, colour in zip(specs, colours(len(specs))):
        sim = spec.sim
        if sim is None:
            continue
        vd = 100 * sim.series["v_top"] / sim.diameter_m
        axes[0].plot(vd, sim.series["broken_bonds"], color=colour, lw=2, label=f"{spec.name} all")
        b = sim.broken
        if b:
            for kind, ls in (("matrix", "--"), ("itz", ":")):
                n = sum(b[k] for k in b if k.startswith(kind))
                name = "ITZ" if kind == "itz" else kind
                axes[0].plot(vd, n, color=colour, ls=ls, label=f"{spec.name} {name}")
            for mode, ls in (("tension", "-"), ("shear", "--")):
                n = sum(b[k] for k in b if k.endswith(mode))
                axes[1].plot(vd, n, color=colour, ls=ls, label=f"{spec.name} {mode}")
    axes[0].set_title("(a) by kind", fontsize=10)
    axes[1].set_title("(b) by mode", fontsize=10)
    for ax in axes:
        ax.set_xlabel("normalised top displacement v/D [%]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("broken bonds n [-]")
    fig.suptitle("Broken bonds against v/D (paper Fig. 9)")
    rows = []
    for spec in specs:
        by = spec.metrics.get("broken_bonds_by") or {}
        if by:
            itz = by.get("itz_tension_end", 0) + by.get("itz_shear_end", 0)
            rows.append(f"{spec.label}: {by.get('total_peak')} of {by.get('total_end')} broken by "
                        f"the peak, {itz} in the ITZ")
    caption = ("Cumulative number of broken bonds against v/D: (a) all, in the cement matrix "
               "(matrix-matrix) and in the ITZ (aggregate-matrix); (b) by failure mode "
               "(tension: normal force past T R^2; shear: Mohr-Coulomb). " + "; ".join(rows) + ".")
    add_caption(fig, caption)
    return [("fig09_broken_bonds", fig, caption)]


def fig_coordination(report):
    """Fig. 11: coordination number over v/D."""
    specs = report.specs
    if all(spec.sim is None for spec in specs):
        return []
    fig = new_figure()
    ax = fig.add_subplot()
    for spec, colour in zip(specs, colours(len(specs))):
        sim = spec.sim
        if sim is not None:
            ax.plot(100 * sim.series["v_top"] / sim.diameter_m, sim.series["coordination"],
                    color=colour, label=spec.name)
    ax.set_xlabel("normalised top displacement v/D [%]")
    ax.set_ylabel("coordination number N [-]")
    ax.grid(alpha=0.3)
    ax.legend(title="specimen")
    ax.set_title("Coordination number (paper Fig. 11)")
    vals = "; ".join(f"{s.label}: {_num(s.metrics.get('coordination_start'), '.3f')} / "
                     f"{_num(s.metrics.get('coordination_peak'), '.3f')} / "
                     f"{_num(s.metrics.get('coordination_end'), '.3f')}" for s in specs)
    caption = ("Coordination number N = 2 x contacts / particles (loading bodies left out) "
               f"against v/D. Start / peak / end: {vals}.")
    add_caption(fig, caption)
    return [("fig11_coordination", fig, caption)]


def fig_crack_displacements(report):
    """Fig. 13: crack opening and sliding at mid-height at the stored states."""
    specs = report.specs
    fig = new_figure()
    ax = fig.add_subplot()
    any_data = False
    for spec, colour in zip(specs, colours(len(specs))):
        crack = spec.metrics.get("crack_displacements") or {}
        order = ("pre80", "peak", "post80", "end")  # in time, not in v (snap-back)
        pts = [(0.0, 0.0, 0.0)] + [(crack[k]["v_over_D"], crack[k]["normal_mm"],
                                    crack[k]["tangential_mm"]) for k in order
                                   if k in crack and crack[k].get("normal_mm") is not None]
        if len(pts) < 2:
            continue
        any_data = True
        vd, wn, ws = (np.array(p, dtype=float) for p in zip(*pts))
        ax.plot(100 * vd, 1000 * wn, "o-", color=colour, label=rf"{spec.name} normal $\omega$")
        ax.plot(100 * vd, 1000 * ws, "s--", color=colour,
                label=rf"{spec.name} tangential $\delta$")
    ax.set_xlabel("normalised top displacement v/D [%]")
    ax.set_ylabel(r"crack displacement [$\mu$m]")
    ax.grid(alpha=0.3)
    if any_data:
        ax.legend(fontsize=8)
    ax.set_title("Crack displacements at mid-height (paper Fig. 13)")
    caption = ("Normal (opening, omega) and tangential (sliding, delta) crack displacement at "
               "mid-height against v/D, at the start and the stored states in time order (0.8 "
               "P_max before the peak, peak, 0.8 P_max after, end): the jumps of ux and uy "
               "across the localized zone found at the FPZ state, from a least-squares fit over "
               "the mid-height strip.")
    add_caption(fig, caption)
    return [("fig13_crack_displacements", fig, caption)]


def _means_with_intervals(ax, D, values, marker, label):
    """The per-diameter mean of ``values`` and its Student t 95 % interval (error bars; a
    diameter with one finite value gets its mean without a bar)."""
    groups = group_by(D, values)
    summaries = [summarize(v) for v in groups.values()]
    centre = np.array([s.mean for s in summaries])
    low = np.array([s.mean - s.ci_low if s.n >= 2 else 0.0 for s in summaries])
    high = np.array([s.ci_high - s.mean if s.n >= 2 else 0.0 for s in summaries])
    ax.errorbar(list(groups), centre, yerr=[low, high], fmt=marker, color="C0", ms=7,
                capsize=4, zorder=3, label=label)


def fig_size_effect(report):
    """Fig. 15: strength and brittleness angle against D (log axis): every replicate, the
    per-diameter mean with its 95 % interval, the fit with its bootstrap band."""
    specs, fit, experiments = report.specs, report.fit, report.experiments
    fig = new_figure(width=11.0, height=5.0, caption_lines=5)
    ax_s, ax_a = fig.subplots(1, 2)
    D = np.array([s.D_mm for s in specs])
    sig = np.array([s.metrics["sigma_max_MPa"] for s in specs], dtype=float)
    alpha = np.array([np.nan if s.metrics.get("alpha_deg") is None else s.metrics["alpha_deg"]
                      for s in specs], dtype=float)
    done = np.array([s.fitted for s in specs], dtype=bool)
    ax_s.plot(D[done], sig[done], "k.", ms=5, label="DEM, every replicate")
    if done.any():
        _means_with_intervals(ax_s, D[done], sig[done], "D",
                              f"mean per diameter, {100 * CONFIDENCE:g} % CI (Student t)")
    if not done.all():
        ax_s.plot(D[~done], sig[~done], "o", mfc="none", mec="C3",
                  label=incomplete_label(specs))
    if fit is not None:
        grid = np.geomspace(max(D.min() / 2, 1e-3), D.max() * 4, 200)
        p = fit.params
        ax_s.plot(grid, fit(grid), "k-", lw=1,
                  label=(rf"fit $B f_t/\sqrt{{1+D/D_0}}+\sigma_r$: $Bf_t$={p['sigma0']:.2f} MPa, "
                         rf"$D_0$={p['D0']:.0f} mm, $\sigma_r$={p['sigma_r']:.2f} MPa"))
        band = fit.band(grid)
        if band is not None:
            what = (f"{100 * CONFIDENCE:g} % bootstrap band" if fit.boot is not None
                    else "+/- 1 std. (parameter covariance)")
            ax_s.fill_between(grid, band[0], band[1], color="0.8", alpha=0.6,
                              label=f"fit, {what}")
        if p["sigma_r"] > 0:
            ax_s.axhline(p["sigma_r"], color="0.5", ls=":", lw=1, label="asymptote")
    if experiments is not None and len(experiments):
        ax_s.plot(experiments["D_mm"], experiments["sigma_MPa"], "r^", label="experiment")
    ax_s.set_xscale("log")
    ax_s.set_xlabel("specimen diameter D [mm] (log)")
    ax_s.set_ylabel(r"nominal strength $\sigma_{max}$ [MPa]")
    ax_s.grid(alpha=0.3, which="both")
    ax_s.legend(fontsize=7)
    ax_s.set_title("(a) strength", fontsize=10)
    ax_a.plot(D[done], alpha[done], "k.", ms=5, label="DEM, every replicate")
    if np.isfinite(alpha[done]).any():
        _means_with_intervals(ax_a, D[done], alpha[done], "s",
                              f"mean, {100 * CONFIDENCE:g} % CI")
    if not done.all():
        ax_a.plot(D[~done], alpha[~done], "s", mfc="none", mec="C3",
                  label=incomplete_label(specs))
    ax_a.legend(fontsize=7)
    ax_a.set_xscale("log")
    ax_a.set_xlabel("specimen diameter D [mm] (log)")
    unit = (specs[0].metrics.get("alpha") or {}).get("unit_cmod_over_D", "permille")
    ax_a.set_ylabel(r"softening angle $\alpha$ [deg]")
    for ax in (ax_s, ax_a):
        ax.set_xticks(sorted(set(D.tolist())))
        ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax_a.grid(alpha=0.3, which="both")
    ax_a.set_title(r"(b) brittleness angle $\alpha$", fontsize=10)
    fig.suptitle("Size effect (paper Fig. 15)")
    a = specs[0].metrics.get("alpha") or {}
    fit_text = "no fit" if fit is None else (
        f"{fit.model} fit, {fit.weighting}, rms misfit {fit.rms:.3f} MPa")
    band_text = "" if fit is None else (
        f" and its band (grey): {fit.boot_note}" if fit.boot is not None
        else f" ({fit.boot_note}; grey: +/- 1 std. from the parameter covariance, if any)")
    caption = ("(a) Nominal strength sigma_max against D: every replicate (dots), the mean "
               "of each diameter with its 95 % Student t interval, and Bazant's size-effect law "
               f"sigma_N = B f_t / sqrt(1 + D/D0) + sigma_r ({fit_text}){band_text}; "
               "(b) inclination alpha of the initial softening branch of sigma [MPa] against "
               f"CMOD/D [{unit}] to the horizontal (least-squares line between "
               f"{a.get('upper', 0.9)} and {a.get('lower', 0.6)} sigma_max after the peak; "
               "90 deg = vertical drop, larger = more brittle).")
    if experiments is not None and len(experiments):
        caption += " Red triangles: measured strengths."
    if not done.all():
        caption += (" Open red markers: runs left out of the fit (incomplete: their sigma_max a "
                    "lower bound; or of a failure mode not in report.fit_failure_modes).")
    caption += " " + report.fit_note
    add_caption(fig, caption)
    return [("fig15_size_effect", fig, caption)]


def incomplete_label(specs) -> str:
    """The legend label of the specimens among ``specs`` the fit leaves out: ``DEM, left out of
    the fit: D100 (incomplete: max_steps), D25 (pole_crushing)``."""
    return "DEM, left out of the fit: " + ", ".join(s.name for s in specs if not s.fitted)


#: Every figure of the report, in the order of its pages.
FIGURES = [
    fig_sigma_vd,
    fig_p_cmod,
    fig_size_effect,
    fig_energy,
    fig_energy_split,
    fig_broken_bonds,
    maps.fig_broken_map,
    fig_coordination,
    maps.fig_force_network,
    fig_crack_displacements,
    maps.fig_deformed,
]


def make_figures(report) -> list:
    """Every figure of :data:`FIGURES` for ``report``: a list of ``(name, figure, caption)``."""
    return [figure for make in FIGURES for figure in make(report)]
