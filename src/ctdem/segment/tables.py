"""Tables of a segmentation: phase fractions and the aggregate size distribution (CSV).

``phase_fractions.csv``: one row per phase (void, matrix, aggregate) with its code, pixel
count, area in mm^2, area fraction of the specimen (the outside, ``PHASE_OUTSIDE``, is excluded from
every fraction) and the number of objects (voids, aggregates).

``aggregates.csv``: one row per grain: ``label``, ``equivalent_diameter_mm`` (disc of the
same area), ``area_mm2``, ``perimeter_mm`` (scikit-image's 4-connected contour estimate),
``major_axis_mm``, ``minor_axis_mm`` (of the ellipse with the same second moments),
``elongation`` (major / minor, 1 for a disc), ``orientation_deg`` (major axis from the x axis,
counter-clockwise), ``centroid_x_mm``, ``centroid_y_mm`` (x right, y up from the lower-left
corner, as docs/file-formats.md fixes).
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd
from scipy import ndimage
from skimage.measure import regionprops_table

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX, PHASE_NAMES, PHASE_OUTSIDE, PHASE_VOID
from ctdem.formats.hdf5 import atomic_path

__all__ = ["phase_fractions", "aggregate_table", "write_tables"]

logger = logging.getLogger(__name__)

_PHASES = tuple((PHASE_NAMES[code], code)
                for code in (PHASE_VOID, PHASE_MATRIX, PHASE_AGGREGATE))


def phase_fractions(phase: np.ndarray, aggregate_label: np.ndarray,
                    pixel_size_mm: float) -> pd.DataFrame:
    """Area fractions of the specimen per phase.

    Parameters
    ----------
    phase : (M, N) ndarray of uint8
    aggregate_label : (M, N) ndarray of int32
    pixel_size_mm : float

    Returns
    -------
    pandas.DataFrame
        Columns ``phase, code, pixels, area_mm2, area_fraction, objects``.
    """
    inside = int((phase != PHASE_OUTSIDE).sum())
    n_voids = ndimage.label(phase == PHASE_VOID, structure=np.ones((3, 3), bool))[1]
    objects = {"void": n_voids, "matrix": np.nan, "aggregate": int(aggregate_label.max())}
    rows = []
    for name, code in _PHASES:
        pixels = int((phase == code).sum())
        rows.append({"phase": name, "code": code, "pixels": pixels,
                     "area_mm2": pixels * pixel_size_mm ** 2,
                     "area_fraction": pixels / inside if inside else np.nan,
                     "objects": objects[name]})
    return pd.DataFrame(rows)


def aggregate_table(aggregate_label: np.ndarray, pixel_size_mm: float) -> pd.DataFrame:
    """Size and shape of every aggregate, in mm.

    Parameters
    ----------
    aggregate_label : (M, N) ndarray of int32
    pixel_size_mm : float

    Returns
    -------
    pandas.DataFrame
        One row per label; columns as the module notes list.
    """
    props = regionprops_table(aggregate_label, properties=(
        "label", "area", "perimeter", "axis_major_length", "axis_minor_length",
        "orientation", "centroid"))
    p = pixel_size_mm
    rows = aggregate_label.shape[0]
    major = props["axis_major_length"] * p
    minor = props["axis_minor_length"] * p
    area = props["area"] * p * p
    with np.errstate(divide="ignore", invalid="ignore"):
        elongation = np.where(minor > 0, major / np.maximum(minor, 1e-300), np.inf)
    # skimage: angle from the row axis (down) to the major axis; to the x axis (right, y up):
    orientation = (np.degrees(props["orientation"]) + 90.0 + 90.0) % 180.0 - 90.0
    return pd.DataFrame({
        "label": props["label"].astype(int),
        "equivalent_diameter_mm": np.sqrt(4.0 * area / np.pi),
        "area_mm2": area,
        "perimeter_mm": props["perimeter"] * p,
        "major_axis_mm": major,
        "minor_axis_mm": minor,
        "elongation": elongation,
        "orientation_deg": orientation,
        "centroid_x_mm": (props["centroid-1"] + 0.5) * p,
        "centroid_y_mm": (rows - props["centroid-0"] - 0.5) * p,
    })


def write_tables(seg, fractions_path, aggregates_path) -> None:
    """Write ``phase_fractions.csv`` and ``aggregates.csv`` of a :class:`Segmentation`."""
    tables = ((fractions_path, phase_fractions(seg.phase, seg.aggregate_label, seg.pixel_size_mm)),
              (aggregates_path, aggregate_table(seg.aggregate_label, seg.pixel_size_mm)))
    for path, table in tables:
        with atomic_path(path) as tmp:
            table.to_csv(tmp, index=False, float_format="%.6g")
        logger.debug("wrote %s (%d rows)", path, len(table))
