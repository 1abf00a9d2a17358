"""The figure of the cut stage: the specimen with its loading bodies and CMOD gauge."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ctdem.codes import PHASE_LOAD  # noqa: E402
from ctdem.pack.figures import LOAD, VOID_SPECIMEN, draw_spheres, save_figure  # noqa: E402

__all__ = ["specimen_figure"]


def specimen_figure(spec, path):
    """A specimen: phases, the loading bodies (red) and the CMOD gauge particles (boxed)."""
    asm = spec.asm
    fig, ax = plt.subplots(figsize=(7, 7))
    R = spec.diameter / 2 * 1e3
    body = asm.phase != PHASE_LOAD
    ax.add_patch(plt.Circle((0, 0), R, facecolor=VOID_SPECIMEN, edgecolor="k", linewidth=0.5,
                            label="no sphere (macro-voids, pores)"))
    draw_spheres(ax, asm, body)
    # loading bodies: draw only their part near the disc (a rod is a huge sphere)
    for ids in (spec.top, spec.bottom):
        for k in ids:
            circle = plt.Circle((asm.x[k] * 1e3, asm.y[k] * 1e3), asm.r[k] * 1e3,
                                facecolor=LOAD, edgecolor="k", linewidth=0.3, alpha=0.8)
            ax.add_patch(circle)
    gauge = np.concatenate([spec.cmod_left, spec.cmod_right])
    ax.scatter(asm.x[gauge] * 1e3, asm.y[gauge] * 1e3, s=4, c="#1f77b4", marker="s",
               label="CMOD gauge")
    ax.set_xlim(-1.1 * R, 1.1 * R)
    ax.set_ylim(-1.2 * R, 1.2 * R)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.legend(loc="upper right", fontsize=7)
    ax.set_title(f"specimen D = {spec.diameter * 1e3:g} mm: {int(body.sum())} spheres, "
                 f"{asm.cluster_mass.size} clusters, {spec.loading_kind} loading (red), "
                 f"gauge {spec.gauge_length * 1e3:.1f} mm", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)
