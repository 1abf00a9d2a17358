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

The stage's entry point is :func:`run` (what both the CLI verb ``ctdem segment`` and the
Snakemake rule call): it reads the image (:mod:`ctdem.formats.image`), resolves the pixel
size (:func:`resolve_pixel_size`), segments it (:func:`~ctdem.segment.segmentation.segment_image`,
on arrays), writes ``phases.h5`` (:mod:`ctdem.formats.phases`) and the side outputs: the
tables (:mod:`ctdem.segment.tables`) and the overlay (:mod:`ctdem.segment.figures`).
:mod:`ctdem.segment.phantom` draws synthetic slices with a known truth (``ctdem phantom``).
"""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np

from ctdem.errors import InputError
from ctdem.formats.outputs import claim_outputs
from ctdem.segment.segmentation import Segmentation, default_parameters, segment_image

__all__ = ["run", "resolve_pixel_size", "Segmentation", "segment_image"]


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


def run(image, phases, config, *, pixel_size_mm=None, slice_index=None, overlay=None,
        fractions=None, aggregates=None, pixel_size_is_assumption=False) -> Segmentation:
    """Stage 1: read an image, segment it, write ``phases.h5`` and the side outputs.

    What both ``ctdem segment`` and the Snakemake rule ``segment`` call.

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
    pixel_size_is_assumption : bool
        Stored in the file: the pixel size is not measured.

    Returns
    -------
    Segmentation
    """
    from ctdem.formats.image import read_image
    from ctdem.formats.phases import write_phases
    from ctdem.segment.tables import write_tables

    output = Path(phases)
    side = output.parent / "segment"
    overlay = Path(overlay) if overlay else side / "overlay.png"
    fractions = Path(fractions) if fractions else side / "phase_fractions.csv"
    aggregates = Path(aggregates) if aggregates else side / "aggregates.csv"
    params = (config or {}).get("segment") or default_parameters()
    claim_outputs([image], {"-o": output, "--overlay": overlay, "--fractions": fractions,
                            "--aggregates": aggregates})

    grey, info = read_image(image, slice_index)
    size_mm, origin = resolve_pixel_size(pixel_size_mm, info.pixel_size_mm, image)
    seg = segment_image(grey, size_mm, params, source=str(image))

    from ctdem.segment.figures import write_overlay

    start = time.perf_counter()
    write_tables(seg, fractions, aggregates)
    write_overlay(seg, overlay, raw=grey, title=Path(image).name)
    seg.timings_s["side_outputs"] = time.perf_counter() - start
    write_phases(
        output,
        {"phase": seg.phase, "aggregate_label": seg.aggregate_label, "image": seg.image},
        {"pixel_size_m": size_mm * 1e-3,
         "pixel_size_is_assumption": bool(pixel_size_is_assumption),
         "pixel_size_origin": origin,
         "source_image": str(image),
         "slice": info.slice,
         "threshold_void_matrix": seg.thresholds[0],
         "threshold_matrix_aggregate": seg.thresholds[1],
         "n_aggregates": seg.n_aggregates},
        inputs=[image], parameters={"segment": seg.parameters, "pixel_size_mm": size_mm,
                                         "slice": info.slice})
    logger.info("wrote %s (%d aggregates), %s, %s, %s", output, seg.n_aggregates, overlay,
                fractions, aggregates)
    return seg
