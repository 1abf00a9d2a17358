"""The overlay figure of a segmentation: the slice, the phases over it with grain outlines
and labels, and the grey-value histogram with its thresholds."""

from __future__ import annotations

import logging

import numpy as np

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX, PHASE_OUTSIDE, PHASE_VOID
from ctdem.formats.hdf5 import atomic_path

__all__ = ["write_overlay", "PHASE_COLOURS"]

logger = logging.getLogger(__name__)

# RGBA per phase code: void blue, matrix transparent, aggregate orange, outside grey hatch
PHASE_COLOURS = {PHASE_VOID: (0.10, 0.35, 1.00, 0.75), PHASE_MATRIX: (0.0, 0.0, 0.0, 0.0),
                 PHASE_AGGREGATE: (1.00, 0.55, 0.05, 0.40),
                 PHASE_OUTSIDE: (0.45, 0.45, 0.45, 0.85)}
_MAX_LABEL_TEXTS = 150
_MAX_SHOWN_PX = 1000  # larger slices are shown subsampled


def _rgba(phase: np.ndarray) -> np.ndarray:
    rgba = np.zeros(phase.shape + (4,), np.float32)
    for code, colour in PHASE_COLOURS.items():
        rgba[phase == code] = colour
    return rgba


def write_overlay(seg, path, raw=None, title="") -> None:
    """Write the overlay PNG of a :class:`ctdem.segment.Segmentation`.

    Parameters
    ----------
    seg : Segmentation
    path : path-like
        The PNG.
    raw : (M, N) ndarray, optional
        The input slice, shown beside the overlay (the corrected image otherwise).
    title : str
        Figure title (the image's name).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch
    from skimage.segmentation import find_boundaries

    rows, cols = seg.phase.shape
    extent = (0, cols * seg.pixel_size_mm, 0, rows * seg.pixel_size_mm)
    step = max(1, int(np.ceil(max(rows, cols) / _MAX_SHOWN_PX)))  # a figure needs no more
    phase, labels, image = (a[::step, ::step] for a in (seg.phase, seg.aggregate_label, seg.image))
    raw = None if raw is None else raw[::step, ::step]
    panel_w = 5.0
    panel_h = panel_w * rows / cols
    fig = plt.figure(figsize=(3 * panel_w + 1.5, max(panel_h, 3.5) + 1.4), dpi=120)
    axes = [fig.add_axes([0.03 + k * 0.325, 0.16, 0.29, 0.74]) for k in range(3)]
    shown = image if raw is None else raw
    lo, hi = np.percentile(shown, [0.5, 99.5])
    axes[0].imshow(shown, cmap="gray", vmin=lo, vmax=hi, extent=extent, interpolation="nearest")
    axes[0].set_title("input slice" if raw is not None else "corrected slice")
    inside = phase != PHASE_OUTSIDE
    lo, hi = np.percentile(image[inside] if inside.any() else image, [0.5, 99.5])
    axes[1].imshow(image, cmap="gray", vmin=lo, vmax=hi, extent=extent, interpolation="nearest")
    axes[1].imshow(_rgba(phase), extent=extent, interpolation="nearest")
    edges = find_boundaries(labels, mode="inner")
    outline = np.zeros(edges.shape + (4,), np.float32)
    outline[edges] = (0.85, 0.1, 0.0, 1.0)
    axes[1].imshow(outline, extent=extent, interpolation="nearest")
    n = seg.n_aggregates
    if 0 < n <= _MAX_LABEL_TEXTS:
        from scipy import ndimage

        centres = ndimage.center_of_mass(seg.aggregate_label > 0, seg.aggregate_label,
                                         np.arange(1, n + 1))
        for k, (r, c) in enumerate(centres, start=1):
            axes[1].text((c + 0.5) * seg.pixel_size_mm, (rows - r - 0.5) * seg.pixel_size_mm,
                         str(k), color="black", fontsize=5, ha="center", va="center")
    fractions = _fractions(seg.phase)
    axes[1].set_title(f"phases: void {fractions[0]:.1%}, matrix {fractions[1]:.1%}, "
                      f"aggregate {fractions[2]:.1%} ({n} grains)", fontsize=9)
    handles = [Patch(color=PHASE_COLOURS[PHASE_VOID], label="void"),
               Patch(color=PHASE_COLOURS[PHASE_AGGREGATE], label="aggregate"),
               Patch(facecolor="none", edgecolor=(0.85, 0.1, 0), label="grain outline")]
    if (seg.phase == PHASE_OUTSIDE).any():
        handles.append(Patch(color=PHASE_COLOURS[PHASE_OUTSIDE], label="outside"))
    fig.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 0.0),
               ncol=len(handles), fontsize=8, frameon=False)
    for ax in axes[:2]:
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
    counts, edges_h = seg.histogram
    centres_h = 0.5 * (edges_h[1:] + edges_h[:-1])
    axes[2].fill_between(centres_h, counts, step="mid", color="0.6")
    drawn = 0
    for t, name, colour in zip(seg.thresholds, ("void | matrix", "matrix | aggregate"),
                               ("tab:blue", "tab:orange")):
        if np.isfinite(t):
            axes[2].axvline(t, color=colour, lw=1.5, label=f"{name}: {t:.4g}")
            drawn += 1
    axes[2].set_xlabel("corrected grey value" if seg.method == "threshold" else "grey value")
    axes[2].set_ylabel("pixels in the specimen")
    axes[2].set_title("histogram and thresholds" if drawn else f"histogram ({seg.method})")
    if drawn:
        axes[2].legend(fontsize=8)
    axes[2].set_position([0.72, 0.16, 0.26, 0.74])
    fig.suptitle(f"{title}  -  pixel {seg.pixel_size_mm:g} mm", fontsize=10)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
    logger.debug("overlay written to %s (shown every %d px)", path, step)


def _fractions(phase):
    inside = phase != PHASE_OUTSIDE
    total = max(int(inside.sum()), 1)
    return [float((phase == k).sum()) / total for k in (PHASE_VOID, PHASE_MATRIX, PHASE_AGGREGATE)]
