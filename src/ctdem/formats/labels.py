"""Label images: integer images whose values stand for phases, with the map that says which.

Two kinds are read here, both integer TIFF or PNG (8 or 16-bit; a TIFF stack is read at the
slice of the grey image):

- a **label image** (``segment.labels``) made by another tool (ilastik, Fiji's Weka,
  Dragonfly, a neural network): every pixel carries a value, and every value present must be
  mapped;
- a **strokes image** (``segment.strokes``) painted over the slice in any paint program for
  ``segment.method: trained``: 0 where nothing is drawn, a few strokes of each phase's value
  elsewhere.

A **label map** is a string of ``value:phase`` pairs, ``"0:outside,1:void,2:matrix,
3:aggregate"``, the phases named as in :data:`ctdem.codes.PHASE_NAMES` (void, matrix,
aggregate, outside).  :func:`read_label_image` returns the image already mapped to the
``PHASE_*`` codes of :mod:`ctdem.codes` (:data:`UNLABELLED` where a stroke image has nothing).
"""

from __future__ import annotations

import numpy as np

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX, PHASE_OUTSIDE, PHASE_VOID
from ctdem.errors import InputError

__all__ = ["parse_label_map", "read_label_image", "UNLABELLED", "PHASE_BY_NAME"]

PHASE_BY_NAME = {"void": PHASE_VOID, "matrix": PHASE_MATRIX, "aggregate": PHASE_AGGREGATE,
                 "outside": PHASE_OUTSIDE}
"""The phase names a label map may use and their codes."""

UNLABELLED = 254
"""The code of an undrawn pixel of a strokes image (no ``PHASE_*`` code uses it)."""


def parse_label_map(text: str, source="config", field="segment.label_map") -> dict:
    """``"0:outside,1:void"`` -> ``{0: PHASE_OUTSIDE, 1: PHASE_VOID}``.

    Parameters
    ----------
    text : str
        Comma-separated ``value:phase`` pairs; values are non-negative integers, each at most
        once; phases are void, matrix, aggregate or outside.
    source, field : str
        Where the map came from, for error messages.

    Returns
    -------
    dict of int to int
        Label value to ``PHASE_*`` code.

    Raises
    ------
    InputError
        For a malformed pair, an unknown phase or a value given twice.

    Examples
    --------
    >>> parse_label_map("0:outside, 1:void,2:matrix,3:aggregate")
    {0: 255, 1: 0, 2: 1, 3: 2}
    """
    mapping = {}
    fix = "give value:phase pairs such as 0:outside,1:void,2:matrix,3:aggregate"
    for pair in str(text).split(","):
        value, sep, name = pair.partition(":")
        value, name = value.strip(), name.strip().lower()
        if not sep or not value.isdigit():
            raise InputError(source, field, f"{pair.strip()!r} is not value:phase", fix)
        if name not in PHASE_BY_NAME:
            raise InputError(source, field, f"unknown phase {name!r}",
                             f"use {', '.join(PHASE_BY_NAME)}")
        if int(value) in mapping:
            raise InputError(source, field, f"value {value} is mapped twice", fix)
        mapping[int(value)] = PHASE_BY_NAME[name]
    return mapping


def read_label_image(path, mapping: dict, shape, slice_index=None, *, strokes=False,
                     field="--labels", map_field="--label-map") -> np.ndarray:
    """Read a label or strokes image and map its values to phase codes.

    Parameters
    ----------
    path : path-like
        Integer TIFF or PNG (8/16-bit), 2-D or a TIFF stack.
    mapping : dict of int to int
        From :func:`parse_label_map`.
    shape : tuple of int
        The grey slice's shape, which the label image must have.
    slice_index : int, optional
        The slice of a stack (the grey image's slice).
    strokes : bool
        A strokes image: 0 is undrawn (:data:`UNLABELLED`) and must not be mapped.
    field, map_field : str
        The option or key that named the file and the map, for error messages.

    Returns
    -------
    (M, N) ndarray of uint8
        ``PHASE_*`` codes (and :data:`UNLABELLED` for a strokes image).

    Raises
    ------
    InputError
        If the file is missing or unreadable, not integer-valued, of another shape than the
        slice, a stack without a valid slice, or holds values the map does not name.
    """
    from ctdem.formats.image import read_image, read_stack

    raw, info = read_stack(path)
    if info.was_colour:
        raise InputError(path, field, "is a colour image",
                         "save the labels as one-channel 8 or 16-bit integers")
    if raw.ndim == 3:  # a stack: the grey image's slice (a 2-D file is that slice)
        raw, _ = read_image(path, slice_index)
    if not np.array_equal(raw, np.rint(raw)) or raw.min() < 0:
        raise InputError(path, field, f"holds negative or non-integer values ({info.dtype})",
                         "save the labels as 8 or 16-bit unsigned integers")
    values = np.rint(raw).astype(np.int64)
    if values.shape != tuple(shape):
        raise InputError(path, field, f"shape {values.shape} differs from the image's "
                         f"{tuple(shape)}", "give a label image of the slice's size")
    if strokes and 0 in mapping:
        raise InputError("config", map_field, "maps 0, which marks undrawn pixels",
                         "give the strokes values other than 0")
    present = np.unique(values)
    unmapped = [int(v) for v in present if int(v) not in mapping and not (strokes and v == 0)]
    if unmapped:
        listed = ", ".join(str(v) for v in unmapped[:8]) + (" ..." if len(unmapped) > 8 else "")
        raise InputError(path, field, f"values {listed} have no phase in the map",
                         f"add them to {map_field} (value:phase pairs)")
    lookup = np.full(int(present.max()) + 1, UNLABELLED, np.uint8)
    for value, code in mapping.items():
        if value < lookup.size:
            lookup[value] = code
    return lookup[values]
