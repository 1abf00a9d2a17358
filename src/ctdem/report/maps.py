"""Figures of the report that draw the specimen: the paper's Figs. 6/16, 10 and 12.

Each ``fig_*`` function is an entry of :data:`ctdem.report.figures.FIGURES`: it takes the
:class:`~ctdem.report.inputs.ReportData` and returns one ``(name, figure, caption)`` per
specimen whose simulation holds what it draws.  Particles are drawn as circles of their
true radius (matplotlib ``EllipseCollection`` in data units), bonds and contacts as
segments between particle centres.  Coordinates in mm.
"""

from __future__ import annotations

import math

import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.patches import Polygon

from ctdem.report.canvas import add_caption, new_figure

__all__ = ["fig_deformed", "fig_broken_map", "fig_force_network", "auto_magnification"]

PHASE_COLOURS = {1: (0.72, 0.72, 0.72), 2: (0.12, 0.12, 0.12), 3: (0.2, 0.35, 0.9)}


def _draw_particles(ax, x, y, r, phase, alpha=1.0, colours=None):
    colours = colours or PHASE_COLOURS
    face = np.array([colours.get(int(p), (1.0, 0.5, 0.0)) for p in phase])
    coll = EllipseCollection(2 * r, 2 * r, np.zeros_like(r), units="xy", offsets=np.c_[x, y],
                             offset_transform=ax.transData, facecolors=face, edgecolors="none",
                             alpha=alpha)
    coll.set_rasterized(True)  # a bitmap in the PDF: large specimens stay small and fast
    ax.add_collection(coll)


def _frame(ax, D_mm, title):
    lim = 0.5 * D_mm * 1.12
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(title, fontsize=10)


def affine_part(x0, y0, u):
    """Least-squares uniform (affine) part ``a + b x0 + c y0`` of a displacement component."""
    A = np.column_stack([np.ones_like(x0), x0, y0])
    coef, *_ = np.linalg.lstsq(A, u, rcond=None)
    return A @ coef


def auto_magnification(dux, duy, D_m, target=0.03):
    """Factor that shows the largest non-uniform displacement as ``target`` D."""
    top = float(np.max(np.hypot(dux, duy))) if np.size(dux) else 0.0
    return 1.0 if top <= 0 else target * D_m / top


def _bond_segments(x, y, i, j):
    return np.stack([np.c_[x[i], y[i]], np.c_[x[j], y[j]]], axis=1)


def fig_deformed(report):
    """Figs. 6 and 16: deformed specimen with magnified displacements, cracks and FPZ.

    ``report.magnification`` fixes the factor; None chooses it per state
    (:func:`auto_magnification`).
    """
    return [f for spec in report.specs for f in _deformed(spec, report.magnification)]


def _deformed(spec, magnification):
    sim = spec.sim
    if sim is None:
        return []
    states = [s for s in ("post80", "end") if s in sim.snapshots and "ux" in sim.snapshots[s].data]
    if not states:
        return []
    p = sim.particles
    D_mm = spec.D_mm
    fig = new_figure(width=11.0, height=6.2)
    axes = fig.subplots(1, len(states), squeeze=False)[0]
    mags = []
    for ax, name in zip(axes, states):
        shot = sim.snapshots[name]
        ux, uy = shot.data["ux"], shot.data["uy"]
        spec_mask = p["phase"] != 3
        # Magnify what differs from the uniform deformation: the cracks, not the squeeze.
        ax_u = affine_part(p["x0"][spec_mask], p["y0"][spec_mask], ux[spec_mask])
        ay_u = affine_part(p["x0"][spec_mask], p["y0"][spec_mask], uy[spec_mask])
        dux, duy = np.zeros_like(ux), np.zeros_like(uy)
        dux[spec_mask], duy[spec_mask] = ux[spec_mask] - ax_u, uy[spec_mask] - ay_u
        mag = magnification or auto_magnification(dux[spec_mask], duy[spec_mask],
                                                   sim.diameter_m)
        mags.append(mag)
        x = (p["x0"] + ux + (mag - 1.0) * dux) * 1e3
        y = (p["y0"] + uy + (mag - 1.0) * duy) * 1e3
        _draw_particles(ax, x, y, p["r"] * 1e3, p["phase"])
        if "bond_state" in shot.data and "i" in sim.bonds:
            broken = np.asarray(shot.data["bond_state"]) > 0
            seg = _bond_segments(x, y, sim.bonds["i"][broken], sim.bonds["j"][broken])
            ax.add_collection(LineCollection(seg, colors="c", linewidths=1.4, rasterized=True))
        fpz = spec.metrics.get("fpz") or {}
        if name == spec.metrics.get("fpz_state") and fpz.get("width_mm") is not None:
            strip = (spec.metrics.get("analysis_options") or {}).get("fpz_strip_mm", 10.0)
            # the zone at mid-height, along its inclination (0: vertical) across the strip
            dx = 0.5 * strip * math.tan(math.radians(fpz.get("inclination_deg") or 0.0))
            left, right = fpz["left_mm"], fpz["right_mm"]
            ax.add_patch(Polygon([(left - dx, -0.5 * strip), (right - dx, -0.5 * strip),
                                  (right + dx, 0.5 * strip), (left + dx, 0.5 * strip)],
                                 closed=True, facecolor="c", alpha=0.35, edgecolor="c"))
        P = float(shot.attrs.get("P", math.nan))
        _frame(ax, D_mm, f"{name}: P = {P:.0f} N, displacements x {mag:.0f}")
    fig.suptitle(f"Deformed specimen and cracks, {spec.name} (paper Figs. 6 and 16)")
    fw = spec.metrics.get("fpz_width_mm")
    tilt = (spec.metrics.get("fpz") or {}).get("inclination_deg") or 0.0
    along = f", along the broken bonds at {tilt:.0f} deg from the loaded diameter" if tilt else ""
    caption = (f"Specimen {spec.label} at 0.8 P_max after the peak and at the end; the part of "
               f"the displacements that differs from the best-fit uniform deformation is "
               f"magnified (factor in the titles), so cracks open visibly. Black: aggregates "
               f"(rigid clusters), grey: "
               f"cement matrix, white: voids, blue: loading bodies, cyan lines: broken bonds, "
               f"cyan band: localized zone (FPZ) at mid-height, width "
               f"{'n/a' if fw is None else f'{fw:.2f} mm'} from the displacement jump{along}.")
    add_caption(fig, caption)
    return [(f"fig16_deformed_{spec.label}", fig, caption)]


def fig_broken_map(report):
    """Fig. 10: broken bonds up to the peak and after it."""
    return [f for spec in report.specs for f in _broken_map(spec)]


def _broken_map(spec):
    sim = spec.sim
    if sim is None or not {"i", "j", "break_step"} <= set(sim.bonds):
        return []
    p = sim.particles
    x, y = p["x0"] * 1e3, p["y0"] * 1e3
    step_pk = int(spec.metrics["step_peak"])
    bs = sim.bonds["break_step"]
    before = (bs >= 0) & (bs <= step_pk)
    after = bs > step_pk
    itz = sim.bonds.get("kind", np.zeros_like(bs)) == 1
    fig = new_figure(width=11.0, height=6.2)
    axes = fig.subplots(1, 2)
    light = {1: (0.88, 0.88, 0.88), 2: (0.6, 0.6, 0.6), 3: (0.75, 0.8, 0.95)}
    for ax, title, groups in (
            (axes[0], f"(a) up to the peak: {int(before.sum())} broken",
             [(before & ~itz, "k", "matrix"), (before & itz, "tab:orange", "ITZ")]),
            (axes[1], f"(b) after the peak: {int(after.sum())} more (red)",
             [(before, "0.3", "up to the peak"), (after, "r", "after the peak")])):
        _draw_particles(ax, x, y, p["r"] * 1e3, p["phase"], colours=light)
        for mask, colour, label in groups:
            seg = _bond_segments(x, y, sim.bonds["i"][mask], sim.bonds["j"][mask])
            ax.add_collection(LineCollection(seg, colors=colour, linewidths=2.0, label=label,
                                             rasterized=True))
        ax.legend(loc="upper right", fontsize=7)
        _frame(ax, spec.D_mm, title)
    fig.suptitle(f"Broken bonds, {spec.name} (paper Fig. 10)")
    caption = (f"Broken bonds of {spec.label} drawn between the initial centres of their two "
               "particles (light grey: matrix, darker: aggregates): (a) broken up to the peak "
               "load, matrix in black and ITZ in orange; (b) broken between the peak and the end "
               "in red.")
    add_caption(fig, caption)
    return [(f"fig10_broken_map_{spec.label}", fig, caption)]


def fig_force_network(report):
    """Fig. 12: compressive and tensile normal force networks at the peak and the end.

    Strong forces are those above ``report.strong_force_fraction`` of the largest of their
    sign.
    """
    fraction = report.strong_force_fraction
    return [f for spec in report.specs for f in _force_network(spec, fraction)]


def _force_network(spec, fraction):
    sim = spec.sim
    if sim is None:
        return []
    states = [s for s in ("peak", "end") if s in sim.snapshots
              and {"fn", "contact_i", "contact_j"} <= set(sim.snapshots[s].data)]
    if not states:
        return []
    phase = sim.particles["phase"]
    fig = new_figure(width=9.0, height=9.5, caption_lines=3)
    fig.subplots_adjust(top=0.89, hspace=0.4)
    axes = fig.subplots(2, len(states), squeeze=False)
    for col, name in enumerate(states):
        shot = sim.snapshots[name]
        d = shot.data
        x = d.get("x", sim.particles["x0"]) * 1e3
        y = d.get("y", sim.particles["y0"]) * 1e3
        ci, cj, fn = np.asarray(d["contact_i"]), np.asarray(d["contact_j"]), np.asarray(d["fn"])
        keep = (phase[ci] != 3) & (phase[cj] != 3)
        for row, (sign, strong_colour, label) in enumerate(((1, "r", "compressive"),
                                                            (-1, "b", "tensile"))):
            ax = axes[row, col]
            sel = keep & (sign * fn > 0)
            f = sign * fn[sel]
            top = float(f.max()) if f.size else 0.0
            strong = f > fraction * top
            seg = _bond_segments(x, y, ci[sel], cj[sel])
            widths = 0.3 + 2.7 * (f / top if top > 0 else f)
            colours = np.where(strong[:, None], np.array([{"r": (0.85, 0.1, 0.1),
                                                           "b": (0.1, 0.2, 0.9)}[strong_colour]]),
                               np.array([(0.2, 0.65, 0.2)]))
            ax.add_collection(LineCollection(seg, colors=colours, linewidths=widths,
                                             rasterized=True))
            share = 100 * float(strong.mean()) if f.size else math.nan
            above = 100 * float(np.mean(f > f.mean())) if f.size else math.nan
            _frame(ax, spec.D_mm, f"{label}, {name}: max {top:.1f} N\n"
                                  f"> {fraction:g} max: {share:.0f} %, > mean: {above:.0f} %")
    fig.suptitle(f"Normal contact forces, {spec.name} (paper Fig. 12)")
    caption = (f"Normal contact forces of {spec.label} at the peak and at the end (contacts "
               "with the loading bodies left out): top row compressive, bottom row tensile; "
               f"line width proportional to |F_n|; red/blue: strong forces above {fraction:g} of "
               "the largest of their sign, green: weak forces. Titles give the largest force and "
               "the shares of forces above that threshold and above the mean (the paper's Fig. 12 "
               "caption uses the mean, its text the half maximum).")
    add_caption(fig, caption)
    return [(f"fig12_forces_{spec.label}", fig, caption)]
