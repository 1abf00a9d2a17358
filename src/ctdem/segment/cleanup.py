"""From raw class masks to the phase map: ctdem's cleaning, the same for every method.

Whatever classified the pixels (thresholds, an imported label image, a trained classifier),
the result is three masks on the specimen region: ``dark`` (void candidates), ``bright``
(aggregate candidates) and the region itself.  :func:`assemble_phases` then cleans them as
:mod:`ctdem.segment.classify` describes (opening, hole filling, voids below
``min_void_diameter_mm`` and voids open to the outside dropped, touching grains split,
aggregates below ``min_aggregate_diameter_mm`` dropped) and labels what lies outside the
region, and dark pixels connected to it, ``PHASE_OUTSIDE``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX, PHASE_OUTSIDE, PHASE_VOID
from ctdem.errors import InputError
from ctdem.segment.classify import EIGHT_CONNECTED, clean_mask, size_filter
from ctdem.segment.split import split_grains

__all__ = ["SizesPx", "assemble_phases", "phase_fractions_of"]


@dataclass(frozen=True)
class SizesPx:
    """The segment's size limits in pixels: areas of the smallest void and aggregate, the
    opening radius."""

    min_void_px: float
    min_agg_px: float
    open_px: int

    @classmethod
    def of(cls, p, pixel_size_mm):
        """The limits of the ``segment`` parameters ``p`` at ``pixel_size_mm``."""
        area_px = np.pi / 4.0 / pixel_size_mm ** 2
        return cls(area_px * p["min_void_diameter_mm"] ** 2,
                   area_px * p["min_aggregate_diameter_mm"] ** 2,
                   int(round(p["opening_radius_mm"] / pixel_size_mm)))


def assemble_phases(dark, bright, roi, pixel_size_mm, p, source, timings=None):
    """Clean the raw class masks and assemble the phase map and the grain labels.

    Parameters
    ----------
    dark, bright : (M, N) ndarray of bool
        Void and aggregate candidates inside ``roi``.
    roi : (M, N) ndarray of bool
        The specimen region.
    pixel_size_mm : float
    p : dict
        The ``segment`` parameters (sizes, opening, split, ``phases``).
    source : str
        The input, for error messages.
    timings : callable, optional
        Called with a step name after each step (a stopwatch's ``lap``).

    Returns
    -------
    phase : (M, N) ndarray of uint8
    labels : (M, N) ndarray of int32
        Grains 1..N.

    Raises
    ------
    InputError
        When no aggregate is left (unless ``p["phases"]`` is ``void_matrix``).
    """
    lap = timings or (lambda name: None)
    sizes = SizesPx.of(p, pixel_size_mm)
    void = clean_mask(dark, sizes.open_px, sizes.min_void_px)
    void = _voids(void & roi, roi, sizes.min_void_px)
    agg = clean_mask(bright & ~void, sizes.open_px, sizes.min_agg_px) & roi & ~void
    lap("clean")
    depth_px = p["split_depth_mm"] / pixel_size_mm if p["split_touching"] else 0.0
    labels = size_filter(split_grains(agg, depth_px, sizes.min_agg_px), sizes.min_agg_px)
    lap("split")
    outside = ~roi | _open_voids(dark, roi)
    phase = np.full(roi.shape, PHASE_MATRIX, np.uint8)
    phase[void] = PHASE_VOID
    phase[labels > 0] = PHASE_AGGREGATE
    phase[outside] = PHASE_OUTSIDE
    labels[outside] = 0
    labels = size_filter(labels, 1)  # renumber 1..N should a grain have gone outside
    if int(labels.max()) == 0 and p.get("phases") != "void_matrix":
        raise InputError(source, None, "no aggregate found (no grain of equivalent "
                         f"diameter >= {p['min_aggregate_diameter_mm']} mm)",
                         "check the pixel size, or give thresholds in the config")
    lap("assemble")
    return phase, labels.astype(np.int32)


def phase_fractions_of(phase):
    """Area fractions of void, matrix and aggregate in the specimen (outside excluded)."""
    inside = phase != PHASE_OUTSIDE
    total = max(int(inside.sum()), 1)
    return [float((phase == k).sum()) / total for k in (PHASE_VOID, PHASE_MATRIX, PHASE_AGGREGATE)]


def _voids(void, roi, min_area_px):
    """Voids of at least ``min_area_px`` that are closed inside the specimen."""
    labels, n = ndimage.label(void, structure=EIGHT_CONNECTED)
    if n == 0:
        return void
    area = np.bincount(labels.ravel())
    keep = area >= min_area_px
    keep[0] = False
    if not roi.all():
        rim = ndimage.binary_dilation(~roi, structure=EIGHT_CONNECTED)
        keep[np.unique(labels[rim])] = False
    return keep[labels]


def _open_voids(dark, roi):
    """Dark pixels connected to the outside region (surface pits belong to the outside)."""
    if roi.all():
        return np.zeros(roi.shape, bool)
    labels, _ = ndimage.label(dark, structure=EIGHT_CONNECTED)
    rim = ndimage.binary_dilation(~roi, structure=EIGHT_CONNECTED)
    touching = np.unique(labels[rim & dark])
    touching = touching[touching > 0]
    return np.isin(labels, touching)
