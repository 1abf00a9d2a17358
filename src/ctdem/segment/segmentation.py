"""The segmentation of a grey slice held in memory: :func:`segment_image` and its steps."""

from __future__ import annotations

import copy
import functools
import logging
import time
from dataclasses import dataclass, field

import numpy as np

from ctdem.errors import InputError
from ctdem.segment.classify import NoAggregatePeak, dark_threshold, thresholds
from ctdem.segment.cleanup import assemble_phases, phase_fractions_of
from ctdem.segment.filters import denoise, fit_bias
from ctdem.segment.roi import specimen_region

__all__ = ["Segmentation", "Stopwatch", "default_parameters", "segment_image", "check_image",
           "log_result", "ONE_PEAK_FIX"]


logger = logging.getLogger(__name__)

ONE_PEAK_FIX = ("if the aggregates differ from the paste in texture only, give --labels FILE "
                "(a label image made elsewhere) or --method trained --strokes FILE (a few "
                "strokes per phase); or give thresholds in the config, or segment.phases: "
                "void_matrix for a mortar")
"""What an error says when the solid's histogram has one peak: the three ways on."""


@dataclass
class Segmentation:
    """The result of :func:`segment_image`.

    Attributes
    ----------
    phase : (M, N) ndarray of uint8
        0 void, 1 matrix, 2 aggregate, 255 outside the specimen.
    aggregate_label : (M, N) ndarray of int32
        0 no grain, 1..N one label per aggregate.
    image : (M, N) ndarray of float32
        The denoised, bias-corrected grey image (the input's grey scale).
    thresholds : tuple of float
        ``(void | matrix, matrix | aggregate)`` in the grey values of ``image``.
    pixel_size_mm : float
    histogram : tuple of ndarray
        ``(counts, edges)`` of the specimen's grey values of ``image``.
    bias : (M, N) ndarray of float32
        The trend that was subtracted.
    parameters : dict
        The segment configuration used.
    timings_s : dict
        Wall time of each step.
    method : str
        ``"threshold"``, ``"labels"`` (imported) or ``"trained"``.
    model : object or None
        The trained classifier (:class:`ctdem.segment.trained.TrainedModel`), ``"trained"`` only.
    """

    phase: np.ndarray
    aggregate_label: np.ndarray
    image: np.ndarray
    thresholds: tuple
    pixel_size_mm: float
    histogram: tuple
    bias: np.ndarray
    parameters: dict
    timings_s: dict = field(default_factory=dict)
    method: str = "threshold"
    model: object = None

    @property
    def n_aggregates(self) -> int:
        """Number of aggregate grains."""
        return int(self.aggregate_label.max())


def default_parameters() -> dict:
    """A fresh copy of the schema's defaults of the ``segment`` section."""
    return copy.deepcopy(_schema_defaults())


@functools.lru_cache(maxsize=1)
def _schema_defaults() -> dict:
    from ctdem.config import defaults

    return defaults()["segment"]


def segment_image(image: np.ndarray, pixel_size_mm: float, params: dict | None = None,
                  source: str = "image") -> Segmentation:
    """Segment one 2-D grey slice.

    Parameters
    ----------
    image : (M, N) ndarray
        Grey values, any dtype (8/16-bit, float).
    pixel_size_mm : float
        Pixel size in mm.
    params : dict, optional
        The ``segment`` section of the configuration (defaults for missing keys).
    source : str
        Name of the input, for error messages.

    Returns
    -------
    Segmentation

    Raises
    ------
    InputError
        For an empty, constant or non-finite image, a non-positive pixel size, an image
        smaller than the smallest aggregate, or when no aggregate is found.

    Examples
    --------
    >>> from ctdem.segment.phantom import make_phantom
    >>> ph = make_phantom(size_mm=(30, 30), pixel_size_mm=0.2, seed=1)
    >>> seg = segment_image(ph.image, 0.2)
    >>> seg.phase.dtype, seg.n_aggregates > 0
    (dtype('uint8'), True)
    """
    p = {**default_parameters(), **(params or {})}
    image = np.asarray(image)
    check_image(image, pixel_size_mm, p, source)
    watch = Stopwatch()
    den = denoise(image, p["denoise"], p["denoise_size_px"])
    watch.lap("denoise")
    roi = _region(den, image, pixel_size_mm, p, source)
    watch.lap("roi")
    corrected, bias = _correct_bias(den, roi, pixel_size_mm, p, source)
    watch.lap("bias")
    (t1, t2), counts, edges = _final_thresholds(corrected[roi], p, source)
    watch.lap("thresholds")
    logger.info("thresholds: void | matrix %.4g, matrix | aggregate %.4g", t1, t2)
    dark = roi & (corrected < t1)
    if p["phases"] == "void_matrix":
        bright, t2 = np.zeros_like(roi), np.nan
    else:
        bright = roi & (corrected >= t2)
    phase, labels = assemble_phases(dark, bright, roi, pixel_size_mm, p, source, watch.lap)
    log_result(phase, labels)
    return Segmentation(phase=phase, aggregate_label=labels,
                        image=corrected.astype(np.float32), thresholds=(float(t1), float(t2)),
                        pixel_size_mm=float(pixel_size_mm), histogram=(counts, edges),
                        bias=bias, parameters=p, timings_s=watch.timings)


def log_result(phase, labels):
    """One log line: the number of grains and the phase fractions."""
    logger.info("%d aggregates; fractions of the specimen: void %.3f, matrix %.3f, "
                "aggregate %.3f", int(labels.max()), *phase_fractions_of(phase))


class Stopwatch:
    """Wall time of consecutive steps: :meth:`lap` books the time since the last lap."""

    def __init__(self):
        self.timings = {}
        self._clock = time.perf_counter()

    def lap(self, name):
        now = time.perf_counter()
        self.timings[name] = now - self._clock
        self._clock = now


def _region(den, raw, pixel_size_mm, p, source):
    """Step 2: the specimen region (True inside), checked to hold at least one aggregate.

    Dark is below the given void | matrix threshold, else below the histogram's
    :func:`~ctdem.segment.classify.dark_threshold`; large regions of grey exactly 0 in the
    image as read (``raw``) are outside on both paths (:mod:`ctdem.segment.roi`)."""
    if p["thresholds"] is not None:
        t_dark = float(p["thresholds"][0])
    else:
        try:
            t_dark = dark_threshold(den.ravel(), p["histogram_bins"], p["threshold_method"])
        except ValueError as exc:
            raise InputError(source, None, f"cannot classify: {exc}",
                             "give an image with void, matrix and aggregate grey levels") \
                from None
    roi = specimen_region(den, pixel_size_mm, p["roi"], t_dark, p["outside_min_diameter_mm"],
                          p["roi_circle_mm"], p["roi_mask"], source="config", raw=raw)
    if roi.sum() < np.pi / 4 * (p["min_aggregate_diameter_mm"] / pixel_size_mm) ** 2:
        raise InputError(source, "segment.roi", "the specimen region is smaller than one "
                         "aggregate", "check roi, roi_circle_mm or outside_min_diameter_mm")
    return roi


def _correct_bias(den, roi, pixel_size_mm, p, source):
    """Step 3: fit the brightness bias on the matrix pixels and subtract it, twice.

    Returns the corrected image and the bias (zeros without ``bias_correction``)."""
    corrected = den
    bias = np.zeros(den.shape, np.float32)
    centre = _centre_px(p["bias_centre_mm"], den.shape, pixel_size_mm)
    for _ in range(2 if p["bias_correction"] != "none" else 0):
        (t1, t2), _, _ = _thresholds(corrected[roi], p, source)
        matrix = roi & (corrected >= t1) & (corrected < t2)
        bias = fit_bias(den, matrix, p["bias_correction"], p["bias_degree"], centre)
        corrected = den - bias
    return corrected, bias


def _final_thresholds(values, p, source):
    """Step 4: the thresholds (given, or found) and the histogram of the specimen's values."""
    if p["thresholds"] is not None:
        t1, t2 = (float(t) for t in p["thresholds"])
        if not t1 < t2:
            raise InputError("config", "segment.thresholds", f"{p['thresholds']} is not "
                             "increasing", "give [void|matrix, matrix|aggregate] with t1 < t2")
        _, counts, edges = _thresholds(values, p, source)
        return (t1, t2), counts, edges
    return _thresholds(values, p, source, final=p["phases"] == "void_matrix_aggregate")


def _thresholds(values, p, source, final=False):
    try:
        return thresholds(values, p["histogram_bins"], p["threshold_method"],
                          require_peaks=final)
    except NoAggregatePeak as exc:
        raise InputError(source, None, f"no aggregate found ({exc}: the solid's histogram "
                         "has one peak)", ONE_PEAK_FIX) from None
    except ValueError as exc:
        raise InputError(source, None, f"cannot classify: {exc}",
                         "give an image with void, matrix and aggregate grey levels") from None


def _centre_px(centre_mm, shape, pixel_size_mm):
    if centre_mm is None:
        return None
    x_mm, y_mm = centre_mm
    return (shape[0] - y_mm / pixel_size_mm - 0.5, x_mm / pixel_size_mm - 0.5)


def check_image(image, pixel_size_mm, p, source):
    """Refuse what no method can segment: not 2-D, empty, non-finite, constant, a bad pixel
    size, smaller than one aggregate (:class:`~ctdem.errors.InputError`)."""
    if image.ndim != 2:
        raise InputError(source, None, f"expected a 2-D slice, got shape {image.shape}",
                         "give one slice (--slice K for a stack)")
    if image.size == 0:
        raise InputError(source, None, "the image is empty", "give a non-empty image")
    bad = ~np.isfinite(image)
    if bad.any():
        raise InputError(source, None, f"{int(bad.sum())} pixels are NaN or infinite",
                         "replace or crop them")
    if image.min() == image.max():
        raise InputError(source, None, f"the image is constant (all pixels {image.flat[0]})",
                         "give a CT slice with contrast between phases")
    if not (isinstance(pixel_size_mm, (int, float, np.floating)) and np.isfinite(pixel_size_mm)
            and pixel_size_mm > 0):
        raise InputError(source, "pixel_size_mm", f"must be a positive number, got "
                         f"{pixel_size_mm!r}", "give --pixel-size-mm P")
    extent_mm = min(image.shape) * pixel_size_mm
    if extent_mm < p["min_aggregate_diameter_mm"]:
        raise InputError(source, None, f"the image ({image.shape[0]} x {image.shape[1]} px, "
                         f"{extent_mm:.3g} mm across) is smaller than the smallest aggregate "
                         f"({p['min_aggregate_diameter_mm']} mm)",
                         "check the pixel size or give a larger image")
