"""The phase map file (``phases.h5``, docs/file-formats.md): phase codes and grain labels.

:data:`PHASES_DATASETS` and :data:`PHASES_ATTRS` are the file's layout, once:
:func:`write_phases` (stage 1, segment) writes them and :func:`read_phases` (stage 2, pack)
reads and checks them.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX, PHASE_OUTSIDE, PHASE_VOID
from ctdem.errors import InputError
from ctdem.formats import hdf5
from ctdem.formats.hdf5 import Dataset

__all__ = ["PHASES_DATASETS", "PHASES_ATTRS", "write_phases", "read_phases"]

PHASES_DATASETS = (
    Dataset("phase", "uint8", "label"),  # PHASE_* codes of codes.py
    Dataset("aggregate_label", "int32", "label"),  # 0 no grain, 1..N one per grain
    Dataset("image", "float32", "1", required=False),  # the corrected grey image, for figures
)
"""The datasets of ``phases.h5``: (name, dtype, unit, whether :func:`read_phases` needs it)."""

PHASES_ATTRS = ("pixel_size_m", "pixel_size_is_assumption", "pixel_size_origin",
                "source_image", "slice", "threshold_void_matrix",
                "threshold_matrix_aggregate", "n_aggregates", "segment_method")
"""The root attributes :func:`write_phases` writes (``pixel_size_m`` in m, the rest plain;
the thresholds are NaN for an imported or trained segmentation)."""

_PHASE_CODES = (PHASE_VOID, PHASE_MATRIX, PHASE_AGGREGATE, PHASE_OUTSIDE)


def write_phases(path, arrays: Mapping[str, np.ndarray], attrs: Mapping, inputs=(),
                 parameters=None):
    """Write ``phases.h5`` atomically.

    Parameters
    ----------
    path : path-like
    arrays : mapping of str to (M, N) ndarray
        One array per name of :data:`PHASES_DATASETS`, stored in its dtype.
    attrs : mapping
        Exactly the root attributes of :data:`PHASES_ATTRS`.
    inputs, parameters
        Provenance (:func:`ctdem.formats.hdf5.provenance`).

    Raises
    ------
    ValueError
        When ``arrays`` or ``attrs`` do not match the table (a programming error).
    """
    names = {d.name for d in PHASES_DATASETS}
    if set(arrays) != names or set(attrs) != set(PHASES_ATTRS):
        raise ValueError(f"phases.h5 takes the datasets {sorted(names)} and the attributes "
                         f"{list(PHASES_ATTRS)}, got {sorted(arrays)} and {sorted(attrs)}")
    datasets = {d.name: (np.asarray(arrays[d.name], d.dtype), d.unit) for d in PHASES_DATASETS}
    return hdf5.write_h5(path, datasets, attrs, inputs=inputs, parameters=parameters)


def read_phases(path):
    """Read and check a phase map (``phases.h5``).

    Returns
    -------
    phase : (M, N) uint8 ndarray
    label : (M, N) int32 ndarray
    pixel_size : float
        m.

    Raises
    ------
    InputError
        Missing datasets, wrong units, missing or non-positive ``pixel_size_m``, shapes that
        differ, or phase codes outside {0, 1, 2, 255}.
    """
    units = hdf5.table_units(PHASES_DATASETS)
    data = hdf5.read_datasets(path, list(units), units=units)
    dtypes = {d.name: d.dtype for d in PHASES_DATASETS}
    attrs = hdf5.read_attrs(path)
    size = attrs.get("pixel_size_m")
    if size is None or not np.isfinite(size) or not float(size) > 0:
        raise InputError(path, "pixel_size_m", f"missing or not positive ({size!r})",
                         "store the pixel size in m as a root attribute")
    phase = np.asarray(data["phase"])
    label = np.asarray(data["aggregate_label"]).astype(dtypes["aggregate_label"])
    if phase.ndim != 2 or phase.shape != label.shape:
        raise InputError(path, "/aggregate_label",
                         f"shape {label.shape} differs from /phase {phase.shape}",
                         "write both maps on the same 2-D pixel grid")
    bad = ~np.isin(phase, _PHASE_CODES)
    if bad.any():
        raise InputError(path, "/phase", f"{int(bad.sum())} pixels with codes outside "
                         "{0, 1, 2, 255}", "use 0 void, 1 matrix, 2 aggregate, 255 outside")
    if not (phase == PHASE_MATRIX).any():
        raise InputError(path, "/phase", "no matrix pixels", "check the segmentation")
    return phase.astype(dtypes["phase"]), label, float(size)
