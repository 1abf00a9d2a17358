"""Stage 1, segment: a CT slice of concrete to a phase map (void, matrix, aggregate, outside).

The steps, each in its own module:

1. denoise (median by default; :mod:`ctdem.segment.filters` says why);
2. find the specimen region, label what lies outside ``PHASE_OUTSIDE``
   (:mod:`ctdem.segment.roi`);
3. fit and subtract the smooth brightness bias on the matrix pixels, twice, reclassifying in
   between (:func:`ctdem.segment.filters.fit_bias`);
4. classify void / matrix / aggregate by three-class Otsu refined to the mode midpoints, or
   by given thresholds (:func:`ctdem.segment.classify.thresholds`);
5. clean (opening, hole filling), drop voids below ``min_void_diameter_mm`` and voids open to
   the outside, split touching aggregates by a distance-transform watershed and drop
   aggregates below ``min_aggregate_diameter_mm`` (:mod:`ctdem.segment.classify`).

Instead of steps 1-4, a label image made elsewhere (``segment.labels``,
:mod:`ctdem.segment.classmap`) or a random forest trained from strokes (``segment.method:
trained``, :mod:`ctdem.segment.trained`) may classify the pixels; step 5, ctdem's cleaning
(:mod:`ctdem.segment.cleanup`), follows every method.

The stage's entry point is :func:`run` (what both the CLI verb ``ctdem segment`` and the
Snakemake rule call): it reads the image (:mod:`ctdem.formats.image`), resolves the pixel
size (:func:`resolve_pixel_size`), segments it (:func:`~ctdem.segment.segmentation.segment_image`,
on arrays), writes ``phases.h5`` (:mod:`ctdem.formats.phases`) and the side outputs: the
tables (:mod:`ctdem.segment.tables`) and the overlay (:mod:`ctdem.segment.figures`).
Several slices of a 3-D stack, one phase map each (``ctdem segment --slices``):
:func:`ctdem.segment.stack.run_stack`.
:mod:`ctdem.segment.phantom` draws synthetic slices with a known truth (``ctdem phantom``).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ctdem.errors import InputError
from ctdem.formats.outputs import claim_outputs
from ctdem.segment.segmentation import Segmentation, default_parameters, segment_image

__all__ = ["run", "resolve_pixel_size", "Segmentation", "SliceOutputs", "segment_image"]


logger = logging.getLogger(__name__)


def resolve_pixel_size(given_mm, metadata_mm, path) -> tuple[float, str]:
    """The pixel size to use: the given one, else the file's metadata, else an error.

    Returns
    -------
    pixel_size_mm : float
    origin : str
        ``"given"`` or ``"metadata"``.
    """
    if given_mm is not None:
        if not (np.isfinite(given_mm) and given_mm > 0):
            raise InputError(path, "pixel_size_mm", f"must be positive, got {given_mm}",
                             "give --pixel-size-mm P with P > 0")
        return float(given_mm), "given"
    if metadata_mm is not None and np.isfinite(metadata_mm) and metadata_mm > 0:
        logger.info("%s: pixel size %.6g mm from the file's metadata", path, metadata_mm)
        return float(metadata_mm), "metadata"
    raise InputError(path, "pixel_size_mm", "no pixel size given and none in the file's metadata",
                     "give --pixel-size-mm P (mm per pixel)")


@dataclass(frozen=True)
class SliceOutputs:
    """The files of one segmented slice: ``phases.h5`` and its side outputs."""

    phases: Path
    overlay: Path
    fractions: Path
    aggregates: Path

    @classmethod
    def beside(cls, phases, side=None, overlay=None, fractions=None, aggregates=None):
        """``phases`` and the side outputs given, else ``<side>/{overlay.png,
        phase_fractions.csv, aggregates.csv}`` (``side``: ``<phases' folder>/segment``)."""
        phases = Path(phases)
        side = Path(side) if side else phases.parent / "segment"
        return cls(phases, Path(overlay) if overlay else side / "overlay.png",
                   Path(fractions) if fractions else side / "phase_fractions.csv",
                   Path(aggregates) if aggregates else side / "aggregates.csv")

    def claims(self, suffix="") -> dict:
        """The outputs keyed by their options, for :func:`~ctdem.formats.outputs.claim_outputs`."""
        return {f"-o{suffix}": self.phases, f"--overlay{suffix}": self.overlay,
                f"--fractions{suffix}": self.fractions, f"--aggregates{suffix}": self.aggregates}


def run(image, phases, config, *, pixel_size_mm=None, slice_index=None, overlay=None,
        fractions=None, aggregates=None, model_output=None,
        pixel_size_is_assumption=False) -> Segmentation:
    """Stage 1: read an image, segment it, write ``phases.h5`` and the side outputs.

    What both ``ctdem segment`` and the Snakemake rule ``segment`` call; several slices of a
    stack: :func:`ctdem.segment.stack.run_stack`.

    Parameters
    ----------
    image : path-like
        The CT image (see :func:`ctdem.formats.image.read_image`).
    phases : path-like
        ``phases.h5`` (:mod:`ctdem.formats.phases`).
    config : dict or None
        The validated configuration (its ``segment`` section is used; the schema's defaults
        where it has none, or for ``None``).
    pixel_size_mm : float, optional
        Overrides the file's metadata; required when the file has none.
    slice_index : int, optional
        Slice of a 3-D stack.
    overlay, fractions, aggregates : path-like, optional
        Side outputs; by default ``<output folder>/segment/{overlay.png,
        phase_fractions.csv, aggregates.csv}``.
    model_output : path-like, optional
        Where a model trained from strokes is saved (:mod:`ctdem.formats.segmenter`); by
        default ``<output folder>/segment/model.joblib``.
    pixel_size_is_assumption : bool
        Stored in the file: the pixel size is not measured.

    Returns
    -------
    Segmentation
    """
    from ctdem.formats.image import read_image

    outputs = SliceOutputs.beside(phases, None, overlay, fractions, aggregates)
    params = parameters_of(config)
    method = method_of(params)
    trains = method == "trained" and params["model"] is None
    model_output = (Path(model_output) if model_output else outputs.phases.parent / "segment"
                    / "model.joblib") if trains else None
    inputs = inputs_of(image, params, trains)
    claim_outputs(inputs, {**outputs.claims(), "--model-output": model_output})

    grey, info = read_image(image, slice_index)
    size_mm, origin = resolve_pixel_size(pixel_size_mm, info.pixel_size_mm, image)
    model = None
    strokes_slice = params["strokes_slice"]
    if trains and strokes_slice is not None and strokes_slice != info.slice:
        model = trained_model(read_image(image, strokes_slice)[0], size_mm, params,
                              str(image), strokes_slice)
    seg = METHODS[method](grey, size_mm, params, str(image), slice_index, model)
    write_slice(seg, grey, outputs, image, info.slice, size_mm, origin, inputs,
                pixel_size_is_assumption, model_output)
    return seg


def parameters_of(config) -> dict:
    """The ``segment`` section of ``config`` over the schema's defaults."""
    return {**default_parameters(), **((config or {}).get("segment") or {})}


def inputs_of(image, params, trains) -> list:
    """The files a segmentation reads: the image, a label image, strokes (when it trains),
    a model."""
    return [image] + [params[key] for key in ("labels", "strokes", "model") if params[key]
                      and (key != "strokes" or trains)]


def write_slice(seg, grey, outputs, image, slice_index, size_mm, origin, inputs,
                pixel_size_is_assumption=False, model_output=None):
    """Write a model trained from strokes (when ``model_output``), the tables, the overlay and
    then ``phases.h5`` of one slice, each atomically.

    Parameters
    ----------
    seg : Segmentation
    grey : (M, N) ndarray
        The slice as read (the overlay's background).
    outputs : SliceOutputs
    image : path-like
        The source image, stored in ``phases.h5``.
    slice_index : int
        The slice of a stack, -1 for a 2-D image (the ``slice`` attribute).
    size_mm : float
    origin : str
        Where the pixel size came from (:func:`resolve_pixel_size`).
    inputs : list of path-like
        Provenance (hashed).
    pixel_size_is_assumption : bool
    model_output : path-like, optional
    """
    from ctdem.formats.phases import write_phases
    from ctdem.segment.figures import write_overlay
    from ctdem.segment.tables import write_tables

    start = time.perf_counter()
    if model_output is not None:
        from ctdem.formats.segmenter import write_segmenter

        write_segmenter(model_output, seg.model)
    write_tables(seg, outputs.fractions, outputs.aggregates)
    write_overlay(seg, outputs.overlay, raw=grey, title=Path(image).name
                  + (f" (slice {slice_index})" if slice_index >= 0 else ""))
    seg.timings_s["side_outputs"] = time.perf_counter() - start
    write_phases(
        outputs.phases,
        {"phase": seg.phase, "aggregate_label": seg.aggregate_label, "image": seg.image},
        {"pixel_size_m": size_mm * 1e-3,
         "pixel_size_is_assumption": bool(pixel_size_is_assumption),
         "pixel_size_origin": origin,
         "source_image": str(image),
         "slice": slice_index,
         "threshold_void_matrix": seg.thresholds[0],
         "threshold_matrix_aggregate": seg.thresholds[1],
         "n_aggregates": seg.n_aggregates,
         "segment_method": seg.method},
        inputs=inputs, parameters={"segment": seg.parameters, "pixel_size_mm": size_mm,
                                   "slice": slice_index})
    logger.info("wrote %s (%d aggregates, %s), %s, %s, %s%s", outputs.phases, seg.n_aggregates,
                seg.method, outputs.overlay, outputs.fractions, outputs.aggregates,
                f", {model_output}" if model_output else "")


def trained_model(grey, size_mm, params, source, slice_index):
    """The classifier of method trained: the saved ``model``, else one trained on ``grey``
    (the slice the strokes are drawn on, ``slice_index`` of a strokes stack) from the
    ``strokes``."""
    from ctdem.formats.labels import parse_label_map, read_label_image
    from ctdem.segment.segmentation import check_image
    from ctdem.segment.trained import train

    if params["model"] is not None:
        from ctdem.formats.segmenter import read_segmenter

        return read_segmenter(params["model"])
    if params["strokes"] is None:
        raise InputError("config", "segment.strokes", "method trained needs strokes or a model",
                         "give --strokes FILE (a few strokes per phase) or --model FILE")
    check_image(grey, size_mm, params, source)
    mapping = parse_label_map(params["stroke_map"], field="segment.stroke_map")
    strokes = read_label_image(params["strokes"], mapping, grey.shape, slice_index,
                               strokes=True, field="segment.strokes",
                               map_field="segment.stroke_map")
    return train(grey, strokes, size_mm, params["trained"], source=params["strokes"])


def method_of(params) -> str:
    """``"labels"`` when a label image is given, else ``segment.method``."""
    if params["labels"] is None:
        return params["method"]
    if params["method"] != "threshold":
        raise InputError("config", "segment.labels", f"given with method {params['method']}",
                         "give either a label image or method trained, not both")
    return "labels"


def _by_threshold(grey, size_mm, params, source, slice_index, model):
    return segment_image(grey, size_mm, params, source=source)


def _by_labels(grey, size_mm, params, source, slice_index, model):
    from ctdem.formats.labels import parse_label_map, read_label_image
    from ctdem.segment.classmap import segment_class_map
    from ctdem.segment.segmentation import check_image

    check_image(grey, size_mm, params, source)
    mapping = parse_label_map(params["label_map"], field="segment.label_map")
    classes = read_label_image(params["labels"], mapping, grey.shape, slice_index,
                               field="segment.labels", map_field="segment.label_map")
    return segment_class_map(grey, classes, size_mm, params, source=params["labels"],
                             method="labels")


def _by_training(grey, size_mm, params, source, slice_index, model):
    from ctdem.segment.classmap import segment_class_map
    from ctdem.segment.segmentation import Stopwatch, check_image
    from ctdem.segment.trained import predict

    check_image(grey, size_mm, params, source)
    watch = Stopwatch()
    if model is None:
        model = trained_model(grey, size_mm, params, source, slice_index)
    watch.lap("train")
    classes = predict(model, grey, size_mm, source=source)
    watch.lap("predict")
    seg = segment_class_map(grey, classes, size_mm, params, source=source, method="trained",
                            watch=watch)
    seg.model = model
    return seg


METHODS = {"threshold": _by_threshold, "labels": _by_labels, "trained": _by_training}
"""Each way of classifying a slice: ``(grey, pixel_size_mm, params, source, slice, model) ->
Segmentation`` (``model``: a trained classifier for method trained, else ``None``, and
``None`` trains one); ctdem's cleaning follows in every one."""
