"""Slices of a 3-D stack as sources of replicates: one phase map per slice of a range.

``ctdem segment STACK.tif --slices 20:400:40 -o DIR/`` segments slices 20, 60, ..., 380 of the
stack, each an independent meso-structure, and writes for each slice ``k``::

    DIR/phases_z0020.h5                 the phase map, its ``slice`` attribute = 20
    DIR/segment_z0020/overlay.png       its side outputs, as beside a single phases.h5
    DIR/segment_z0020/phase_fractions.csv
    DIR/segment_z0020/aggregates.csv
    DIR/model.joblib                    method trained from strokes only: the one model

The index has four digits, more for a stack of 10000 slices or more.

The range is ``start:stop[:step]`` with Python's slice semantics: ``stop`` is exclusive, an
omitted ``start`` or ``stop`` is the first or the end of the stack, an omitted ``step`` is 1,
a negative ``start`` or ``stop`` counts from the end.  Unlike Python's, a ``start`` or
``stop`` beyond the stack, a step that is not positive and a range without a slice are
refused, not clipped.

The stack is read slice by slice (:func:`ctdem.formats.image.open_stack`: a TIFF stack
page by page), so a scan larger than the memory can be segmented.  Method trained trains
one model, on the slice the strokes are drawn on (``segment.strokes_slice``, by default the
first slice of the range; the strokes image has the size of one slice, or is a stack of
strokes read at that slice), and applies it to every slice; a saved ``segment.model`` is read
once.  A label image (``segment.labels``) is read at each slice's index when it is a stack.

Everything that can be checked before the first slice is segmented is (the range against
the stack, the outputs, the pixel size, the training), so bad input writes nothing.  Each
file is written atomically, ``phases_z*.h5`` last: a slice whose ``phases_z*.h5`` exists is
complete; a slice that fails later (a blank slice, say) stops the run with the slices before
it written.
"""

from __future__ import annotations

import logging
from pathlib import Path

from ctdem.errors import InputError
from ctdem.formats.outputs import claim_outputs
from ctdem.segment import (
    METHODS,
    SliceOutputs,
    inputs_of,
    method_of,
    parameters_of,
    resolve_pixel_size,
    trained_model,
    write_slice,
)

__all__ = ["run_stack", "parse_slices", "slice_outputs"]

logger = logging.getLogger(__name__)


def parse_slices(text: str, n_slices: int, source="--slices") -> range:
    """The slice indices ``start:stop[:step]`` selects of a stack (see the module notes).

    Parameters
    ----------
    text : str
        ``"20:400:40"``, ``"::10"``, ``"-5:"``.
    n_slices : int
        The stack's slices.
    source : str or path-like
        The stack, for error messages.

    Returns
    -------
    range

    Raises
    ------
    InputError
        For text that is not a range, a non-positive step, a start or stop beyond the stack,
        or a range without a slice.

    Examples
    --------
    >>> list(parse_slices("20:400:40", 500))
    [20, 60, 100, 140, 180, 220, 260, 300, 340, 380]
    >>> list(parse_slices("-2:", 10))
    [8, 9]
    """
    fix = f"give start:stop[:step] with 0 <= start < stop <= {n_slices} (stop exclusive)"
    parts = str(text).split(":")
    try:
        if len(parts) not in (2, 3):
            raise ValueError
        start, stop, step = (int(v) if v.strip() else None for v in parts + [""] * (3 - len(parts)))
    except ValueError:
        raise InputError(source, "--slices", f"{text!r} is not start:stop[:step]", fix) from None
    if step is not None and step <= 0:
        raise InputError(source, "--slices", f"step {step} is not positive", fix)
    if start is not None and not -n_slices <= start < n_slices:
        raise InputError(source, "--slices", f"start {start} is outside the stack of {n_slices} "
                         "slices", fix)
    if stop is not None and not -n_slices <= stop <= n_slices:
        raise InputError(source, "--slices", f"stop {stop} is beyond the stack of {n_slices} "
                         "slices", fix)
    indices = range(n_slices)[slice(start, stop, step)]
    if not indices:
        raise InputError(source, "--slices", f"{text!r} selects no slice", fix)
    return indices


def slice_outputs(folder, slice_index: int, n_slices: int) -> SliceOutputs:
    """The files of slice ``slice_index`` in ``folder`` (the module notes' layout)."""
    tag = f"z{slice_index:0{max(4, len(str(n_slices - 1)))}d}"
    folder = Path(folder)
    return SliceOutputs.beside(folder / f"phases_{tag}.h5", folder / f"segment_{tag}")


def run_stack(image, folder, config, slices: str, *, pixel_size_mm=None, model_output=None,
              pixel_size_is_assumption=False) -> list[Path]:
    """Segment the slices ``slices`` of a stack, one phase map each (``ctdem segment
    --slices``).

    Parameters
    ----------
    image : path-like
        A 3-D stack (:func:`ctdem.formats.image.open_stack`).
    folder : path-like
        The output folder (new, or an earlier one: its files are replaced).
    config : dict or None
        As for :func:`ctdem.segment.run`.
    slices : str
        ``start:stop[:step]`` (:func:`parse_slices`).
    pixel_size_mm : float, optional
        Overrides the stack's metadata.
    model_output : path-like, optional
        Where a model trained from strokes is saved; by default ``<folder>/model.joblib``.
    pixel_size_is_assumption : bool

    Returns
    -------
    list of Path
        The ``phases_z*.h5`` written, in slice order.

    Raises
    ------
    InputError
        For a file that is not a stack, a bad range, an output path that is an ``.h5``
        file, and what :func:`ctdem.segment.run` refuses; before anything is written unless
        a slice itself cannot be segmented.
    """
    from ctdem.formats.image import open_stack

    folder = Path(folder)
    if folder.suffix.lower() in (".h5", ".hdf5"):
        raise InputError(folder, "-o", "with --slices the output is a folder, not a .h5 file",
                         "give -o DIR/ (phases_z<slice>.h5 are written in it)")
    params = parameters_of(config)
    method = method_of(params)
    trains = method == "trained" and params["model"] is None
    model_output = (Path(model_output) if model_output else folder / "model.joblib") \
        if trains else None
    inputs = inputs_of(image, params, trains)
    with open_stack(image) as stack:
        indices = parse_slices(slices, stack.n_slices, image)
        outputs = {k: slice_outputs(folder, k, stack.n_slices) for k in indices}
        claims = {"--model-output": model_output}
        for k, out in outputs.items():
            claims.update(out.claims(f" (slice {k})"))
        claim_outputs(inputs, claims, folders={"-o": folder})
        size_mm, origin = resolve_pixel_size(pixel_size_mm, stack.pixel_size_mm, image)
        model = None
        if method == "trained":
            model = _model(stack, size_mm, params, image, indices[0])
            if model_output is not None:
                from ctdem.formats.segmenter import write_segmenter

                write_segmenter(model_output, model)
        for k, out in outputs.items():
            grey, _ = stack.read(k)
            logger.info("slice %d of %s (%d of %d)", k, image, indices.index(k) + 1,
                        len(indices))
            seg = METHODS[method](grey, size_mm, params, f"{image} (slice {k})", k, model)
            write_slice(seg, grey, out, image, k, size_mm, origin, inputs,
                        pixel_size_is_assumption)
    if model_output is not None:
        logger.info("wrote %s", model_output)
    return [out.phases for out in outputs.values()]


def _model(stack, size_mm, params, image, first):
    """The one model of method trained: read, or trained on the strokes' slice."""
    k = params["strokes_slice"] if params["strokes_slice"] is not None else first
    if params["model"] is None and not 0 <= k < stack.n_slices:
        raise InputError(image, "segment.strokes_slice", f"slice {k} is outside the stack of "
                         f"{stack.n_slices} slices", f"give 0 <= K < {stack.n_slices}")
    grey = stack.read(k)[0] if params["model"] is None else None
    return trained_model(grey, size_mm, params, f"{image} (slice {k})", k)
