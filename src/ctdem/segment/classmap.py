"""A slice classified elsewhere (an imported label image, a trained classifier) to a phase map.

:func:`segment_class_map` takes a map of ``PHASE_*`` codes, one per pixel, and gives it
ctdem's own cleaning (:func:`ctdem.segment.cleanup.assemble_phases`: opening, hole filling,
minimum void and aggregate sizes, the grain split) and specimen region, so that a phase map
from another tool goes through the same rules as one of ctdem's thresholds:

- pixels mapped ``outside`` are outside; with ``roi: auto``, void regions of at least
  ``outside_min_diameter_mm`` are outside too (air a tool called void), with ``circle`` or
  ``mask`` the configured region is intersected, ``none`` keeps all but the mapped outside;
- with ``phases: void_matrix`` aggregates become matrix.

The result is a :class:`~ctdem.segment.segmentation.Segmentation` like the threshold
method's, with no thresholds (NaN) and no bias; its ``image`` is the grey slice as given.
"""

from __future__ import annotations

import numpy as np

from ctdem.codes import PHASE_AGGREGATE, PHASE_OUTSIDE, PHASE_VOID
from ctdem.errors import InputError
from ctdem.segment.cleanup import assemble_phases
from ctdem.segment.roi import region_of_classes, specimen_region
from ctdem.segment.segmentation import Segmentation, Stopwatch, default_parameters, log_result

__all__ = ["segment_class_map"]


def segment_class_map(image, classes, pixel_size_mm, params=None, source="labels",
                      method="labels", watch=None) -> Segmentation:
    """Clean a per-pixel class map into the phase map and grain labels.

    Parameters
    ----------
    image : (M, N) ndarray
        The grey slice (stored in the result for figures and ``phases.h5``).
    classes : (M, N) ndarray of uint8
        ``PHASE_*`` codes per pixel (void, matrix, aggregate, outside).
    pixel_size_mm : float
    params : dict, optional
        The ``segment`` parameters (defaults for missing keys).
    source : str
        The input, for error messages.
    method : str
        Recorded in the result (``"labels"`` or ``"trained"``).
    watch : Stopwatch, optional
        Carries the timings of earlier steps (training, prediction).

    Returns
    -------
    Segmentation

    Raises
    ------
    InputError
        When the specimen region is smaller than one aggregate, or no aggregate is left
        (three phases).

    Examples
    --------
    >>> import numpy as np
    >>> classes = np.ones((100, 100), np.uint8)
    >>> classes[20:60, 20:60] = 2
    >>> seg = segment_class_map(np.zeros((100, 100)), classes, 0.1)
    >>> seg.n_aggregates
    1
    """
    p = {**default_parameters(), **(params or {})}
    watch = watch or Stopwatch()
    classes = np.asarray(classes)
    roi = _region(classes, pixel_size_mm, p, source)
    watch.lap("roi")
    dark = roi & (classes == PHASE_VOID)
    bright = roi & (classes == PHASE_AGGREGATE)
    if p["phases"] == "void_matrix":
        bright[:] = False
    phase, labels = assemble_phases(dark, bright, roi, pixel_size_mm, p, source, watch.lap)
    log_result(phase, labels)
    grey = np.asarray(image, dtype=np.float32)
    values = grey[roi] if roi.any() else grey.ravel()
    lo, hi = np.percentile(values, [0.05, 99.95])
    counts, edges = np.histogram(values, bins=p["histogram_bins"],
                                 range=(float(lo), float(hi) if hi > lo else float(lo) + 1.0))
    return Segmentation(phase=phase, aggregate_label=labels, image=grey,
                        thresholds=(np.nan, np.nan), pixel_size_mm=float(pixel_size_mm),
                        histogram=(counts, edges), bias=np.zeros(grey.shape, np.float32),
                        parameters=p, timings_s=watch.timings, method=method)


def _region(classes, pixel_size_mm, p, source):
    """The specimen: not mapped outside, and inside the configured region."""
    roi = classes != PHASE_OUTSIDE
    if p["roi"] == "auto":
        roi &= region_of_classes(classes == PHASE_VOID, pixel_size_mm,
                                 p["outside_min_diameter_mm"])
    elif p["roi"] != "none":
        roi &= specimen_region(classes, pixel_size_mm, p["roi"], 0.0,
                               p["outside_min_diameter_mm"], p["roi_circle_mm"], p["roi_mask"])
    if roi.sum() < np.pi / 4 * (p["min_aggregate_diameter_mm"] / pixel_size_mm) ** 2:
        raise InputError(source, "segment.roi", "the specimen region is smaller than one "
                         "aggregate", "check the outside values of the map, or roi")
    return roi
