"""Strokes drawn from a phantom's truth, as a user would paint them: for ``method: trained``.

:func:`strokes_from_truth` draws ``lines_per_object`` thin lines through the deepest point of every
void and aggregate (along a random direction, kept ``margin_px`` inside the object, at most
``length_px`` long) and ``matrix_lines`` such lines at random deep points of the matrix (and of
the outside, when there is one).  A phase's stroke never touches another phase, so the
strokes are what a careful user would draw; they cover under 1 % of a 0.1 mm slice (0.7 % on the 50 mm textured phantom).
"""

from __future__ import annotations

import cv2
import numpy as np
from scipy import ndimage

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX, PHASE_OUTSIDE, PHASE_VOID
from ctdem.errors import InputError
from ctdem.formats.labels import UNLABELLED
from ctdem.segment.classify import EIGHT_CONNECTED

__all__ = ["strokes_from_truth", "stroke_image", "write_strokes", "STROKE_VALUES"]

STROKE_VALUES = {PHASE_VOID: 1, PHASE_MATRIX: 2, PHASE_AGGREGATE: 3, PHASE_OUTSIDE: 4}
"""The stroke value of each phase code: the default ``segment.stroke_map``."""


def strokes_from_truth(phase, seed=0, length_px=80, margin_px=2, matrix_lines=60,
                       lines_per_object=1):
    """Stroke lines inside each object of a truth phase map.

    Parameters
    ----------
    phase : (M, N) ndarray of uint8
        Truth ``PHASE_*`` codes.
    seed : int
        Seed of the directions and of the matrix points.
    length_px : int
        Longest stroke.
    margin_px : int
        Strokes stay this far inside their object (fewer pixels for smaller objects).
    matrix_lines : int
        Strokes in the matrix (and as many in the outside, when there is one).
    lines_per_object : int
        Lines through the deepest point of each void and aggregate, at random angles.

    Returns
    -------
    (M, N) ndarray of uint8
        ``PHASE_*`` codes on the strokes, :data:`~ctdem.formats.labels.UNLABELLED` elsewhere
        (:data:`STROKE_VALUES` turns them into a strokes image).
    """
    rng = np.random.default_rng(seed)
    strokes = np.full(phase.shape, UNLABELLED, np.uint8)
    for code in (PHASE_VOID, PHASE_AGGREGATE, PHASE_MATRIX, PHASE_OUTSIDE):
        mask = phase == code
        if not mask.any():
            continue
        depth = ndimage.distance_transform_edt(mask)
        if code in (PHASE_VOID, PHASE_AGGREGATE):
            labels, n = ndimage.label(mask, structure=EIGHT_CONNECTED)
            centres = ndimage.maximum_position(depth, labels, np.arange(1, n + 1))
        else:
            deep = np.flatnonzero(depth.ravel() > 2 * margin_px)
            if deep.size == 0:
                continue
            picks = rng.choice(deep, min(matrix_lines, deep.size), replace=False)
            centres = list(zip(*np.unravel_index(picks, phase.shape)))
        repeat = lines_per_object if code in (PHASE_VOID, PHASE_AGGREGATE) else 1
        for r, c in [centre for centre in centres for _ in range(repeat)]:
            inner = depth > min(margin_px, 0.5 * depth[r, c])
            angle = rng.uniform(0, np.pi)
            half = 0.5 * length_px
            dr, dc = half * np.sin(angle), half * np.cos(angle)
            line = np.zeros(phase.shape, np.uint8)
            cv2.line(line, (int(c - dc), int(r - dr)), (int(c + dc), int(r + dr)), 1, 1)
            # keep the piece of the line that is connected to the centre and deep enough
            pieces, _ = ndimage.label((line > 0) & inner, structure=EIGHT_CONNECTED)
            if pieces[r, c]:
                strokes[pieces == pieces[r, c]] = code
    return strokes


def stroke_image(strokes) -> np.ndarray:
    """The strokes of :func:`strokes_from_truth` as a strokes image: :data:`STROKE_VALUES`,
    0 where nothing is drawn (uint8)."""
    lookup = np.zeros(256, np.uint8)
    for code, value in STROKE_VALUES.items():
        lookup[code] = value
    return lookup[strokes]


def write_strokes(phase, path, seed=0) -> None:
    """Draw strokes from a truth phase map and write them as an 8-bit PNG, atomically."""
    from ctdem.formats.hdf5 import atomic_path

    with atomic_path(path) as tmp:
        if not cv2.imwrite(str(tmp), stroke_image(strokes_from_truth(phase, seed))):
            raise InputError(path, "--strokes", "could not write the image", "give a .png path")
