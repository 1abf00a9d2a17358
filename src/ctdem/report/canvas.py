"""The canvas every report figure is drawn on: its size, its caption, its colours."""

from __future__ import annotations

import textwrap

import matplotlib
from matplotlib.figure import Figure

__all__ = ["CAPTION_WIDTH", "new_figure", "add_caption", "colours"]

CAPTION_WIDTH = 110  # characters per caption line


def _caption_room_in(caption_lines, height_in):
    """Inches kept below the axes for a caption of ``caption_lines`` lines."""
    return 0.6 + 0.16 * caption_lines + 0.06 * height_in


def new_figure(width=8.0, height=5.5, caption_lines=3):
    """A figure with room for a caption of ``caption_lines`` lines at the bottom.

    Parameters
    ----------
    width, height : float
        Figure size in inches.
    caption_lines : int
        Lines kept free below the axes for :func:`add_caption` (it makes more room when
        its caption needs it).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(width, height))
    fig.subplots_adjust(bottom=_caption_room_in(caption_lines, height) / height,
                        top=1.0 - 0.75 / height, left=0.1, right=0.97, wspace=0.3, hspace=0.3)
    return fig


def add_caption(fig, caption: str):
    """Write ``caption``, wrapped at CAPTION_WIDTH characters (the line of the narrowest
    figure, 8 in), at the bottom of ``fig``; a caption longer than the room kept for it
    makes the figure taller by what it lacks, the axes keeping their size."""
    text = textwrap.fill(caption, CAPTION_WIDTH)
    width_in, height_in = fig.get_size_inches()
    pars = fig.subplotpars
    lacking_in = (_caption_room_in(text.count("\n") + 1, height_in)
                  - pars.bottom * height_in)
    if lacking_in > 0:
        taller_in = height_in + lacking_in
        fig.set_size_inches(width_in, taller_in)
        fig.subplots_adjust(bottom=(pars.bottom * height_in + lacking_in) / taller_in,
                            top=1.0 - (1.0 - pars.top) * height_in / taller_in)
    fig.text(0.05, 0.015, text, ha="left", va="bottom", fontsize=8.5)


def colours(n):
    """``n`` colours of the viridis map, one per specimen in order of D."""
    cmap = matplotlib.colormaps["viridis"]
    return [cmap(0.85 * k / max(n - 1, 1)) for k in range(n)]
