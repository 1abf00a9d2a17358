"""Figures of the pack stage: spheres coloured by phase, grading requested vs achieved."""

from __future__ import annotations

import matplotlib
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

from ctdem.codes import PHASE_AGGREGATE, PHASE_LOAD, PHASE_OUTSIDE, PHASE_VOID  # noqa: E402
from ctdem.formats import hdf5  # noqa: E402

__all__ = ["MATRIX", "LOAD", "VOID_SPECIMEN", "draw_spheres", "save_figure", "assembly_figure",
           "grading_figure"]


matplotlib.use("Agg")


MATRIX = "#b9b9b9"


LOAD = "#d62728"


VOID_SPECIMEN = "#cfe0f3"


_CLUSTER_COLOURS = plt.get_cmap("tab20")(np.arange(20))


def _colours(asm):
    colours = np.tile(matplotlib.colors.to_rgba(MATRIX), (asm.n, 1))
    members = asm.cluster >= 0
    colours[members] = _CLUSTER_COLOURS[asm.cluster[members] % 20]
    free_agg = (asm.phase == PHASE_AGGREGATE) & ~members
    colours[free_agg] = matplotlib.colors.to_rgba("#8c564b")
    colours[asm.phase == PHASE_LOAD] = matplotlib.colors.to_rgba(LOAD)
    return colours


def draw_spheres(ax, asm, keep=None, scale=1e3):
    """Draw the spheres ``keep`` (default all) of an assembly on ``ax``, coloured by phase.

    Cluster members take one of 20 colours by cluster, free matrix spheres grey, free
    aggregates brown, loading bodies red; ``scale`` converts m to the axes' unit (mm).
    """
    keep = np.ones(asm.n, bool) if keep is None else keep
    d = 2 * asm.r[keep] * scale
    coll = EllipseCollection(d, d, np.zeros(d.size), units="xy",
                             offsets=np.column_stack([asm.x[keep], asm.y[keep]]) * scale,
                             offset_transform=ax.transData, facecolors=_colours(asm)[keep],
                             edgecolors="k", linewidths=0.1)
    ax.add_collection(coll)


def save_figure(fig, path):
    """Write ``fig`` as a PNG of 150 dpi atomically and close it."""
    with hdf5.atomic_path(path) as tmp:
        fig.savefig(tmp, format="png", dpi=150)
    plt.close(fig)


def assembly_figure(asm, path, phase=None, pixel_size=None):
    """The assembly: clusters in colours, matrix grey, macro-voids white on the phase map."""
    fig, ax = plt.subplots(figsize=(7, 7))
    if phase is not None:
        n_rows, n_cols = phase.shape
        # shades 0 void, 1 matrix, 2 grain pixels, 3 outside: the colours of ``cmap``
        shade = np.select([phase == PHASE_VOID, phase == PHASE_AGGREGATE, phase == PHASE_OUTSIDE],
                          [0, 2, 3], 1)
        cmap = ListedColormap(["#000000", "#f5f5f5", "#f2dcb3", "#7f7f7f"])
        ax.imshow(shade, cmap=cmap, vmin=0, vmax=3, interpolation="nearest",
                  extent=(0, n_cols * pixel_size * 1e3, 0, n_rows * pixel_size * 1e3))
    draw_spheres(ax, asm)
    field = asm.attrs.get("field_m")
    if field is not None:
        field = np.asarray(field) * 1e3
        ax.set_xlim(field[0], field[2])
        ax.set_ylim(field[1], field[3])
    else:
        ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    n_free = int((asm.cluster < 0).sum())
    if phase is not None:
        key = "grey: matrix, colours: clusters, black: macro-voids, tan: grain pixels"
    else:
        key = "grey: matrix, brown: aggregates"
        if asm.attrs.get("random_shape") == "disc" and field is not None:
            ax.add_patch(plt.Circle((0, 0), field[2], fill=False, edgecolor="k", linewidth=0.6))
    ax.set_title(f"assembly: {asm.n} spheres, {asm.cluster_mass.size} clusters, "
                 f"{n_free} free; {key}", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)


def grading_figure(report, path):
    """Cumulative grading (area passing) requested and achieved, from a packing report."""
    rows = report.get("grading", [])
    fig, ax = plt.subplots(figsize=(6, 4))
    if rows:
        edges = [rows[0]["d_min_mm"]] + [g["d_max_mm"] for g in rows]
        req = np.concatenate([[0], np.cumsum([g["requested_percent"] for g in rows])])
        ach = np.concatenate([[0], np.cumsum([g["achieved_percent"] for g in rows])])
        ax.plot(edges, req, "k-o", label="requested")
        ax.plot(edges, ach, "r--s", label="achieved")
        ax.set_xscale("log")
        ax.set_xticks(edges)
        ax.xaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.tick_params(axis="x", labelrotation=45)
    ax.set_xlabel("diameter d (mm)")
    ax.set_ylabel("passing, share of solid area (%)")
    ax.set_ylim(0, 100)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    err = report.get("grading_error_max")
    ax.set_title(f"grading: largest class error {100 * err:.1f} %" if err is not None
                 else "grading", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path)
