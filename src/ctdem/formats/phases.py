"""The phase map file (``phases.h5``, docs/file-formats.md): phase codes and grain labels."""

from __future__ import annotations

import numpy as np

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX, PHASE_OUTSIDE, PHASE_VOID
from ctdem.errors import InputError
from ctdem.formats import hdf5

__all__ = ["read_phases"]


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
    data = hdf5.read_datasets(path, ["phase", "aggregate_label"],
                            units={"phase": "label", "aggregate_label": "label"})
    attrs = hdf5.read_attrs(path)
    size = attrs.get("pixel_size_m")
    if size is None or not np.isfinite(size) or not float(size) > 0:
        raise InputError(path, "pixel_size_m", f"missing or not positive ({size!r})",
                         "store the pixel size in m as a root attribute")
    phase = np.asarray(data["phase"])
    label = np.asarray(data["aggregate_label"]).astype(np.int32)
    if phase.ndim != 2 or phase.shape != label.shape:
        raise InputError(path, "/aggregate_label",
                         f"shape {label.shape} differs from /phase {phase.shape}",
                         "write both maps on the same 2-D pixel grid")
    bad = ~np.isin(phase, [PHASE_VOID, PHASE_MATRIX, PHASE_AGGREGATE, PHASE_OUTSIDE])
    if bad.any():
        raise InputError(path, "/phase", f"{int(bad.sum())} pixels with codes outside "
                         "{0, 1, 2, 255}", "use 0 void, 1 matrix, 2 aggregate, 255 outside")
    if not (phase == PHASE_MATRIX).any():
        raise InputError(path, "/phase", "no matrix pixels", "check the segmentation")
    return phase.astype(np.uint8), label, float(size)
