"""The packing CSV that ``ctdem import`` reads: ``x_m, y_m, r_m[, phase, cluster]``."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ctdem.codes import PHASE_AGGREGATE, PHASE_LOAD, PHASE_MATRIX, PHASE_NAMES
from ctdem.errors import InputError
from ctdem.formats import hdf5

__all__ = ["CSV_PHASES", "read_packing_csv"]

# the ``phase`` column's values: the phase names of codes.py, the loaders by their pole
CSV_PHASES = {**{PHASE_NAMES[code]: code for code in (PHASE_MATRIX, PHASE_AGGREGATE)},
              **{f"{PHASE_NAMES[PHASE_LOAD]}_{pole}": PHASE_LOAD for pole in ("top", "bottom")}}


def read_packing_csv(path):
    """Read and check a packing CSV (``x_m, y_m, r_m[, phase, cluster]``)."""
    path = hdf5.require_file(path)
    try:
        table = pd.read_csv(path, skipinitialspace=True)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(path, None, f"not a readable CSV ({exc.__class__.__name__})",
                         "write a header line x_m,y_m,r_m[,phase,cluster] and one row per "
                         "sphere") from None
    table.columns = [str(c).strip() for c in table.columns]
    missing = [c for c in ("x_m", "y_m", "r_m") if c not in table.columns]
    if missing:
        raise InputError(path, ", ".join(missing), "column missing",
                         "give columns x_m, y_m, r_m (metres), optional phase and cluster")
    if table.empty:
        raise InputError(path, None, "no rows", "add one row per sphere")
    values = {}
    for c in ("x_m", "y_m", "r_m"):
        col = pd.to_numeric(table[c], errors="coerce").to_numpy(float)
        bad = ~np.isfinite(col)
        if bad.any():
            raise InputError(path, c, f"{int(bad.sum())} values not finite numbers (first in "
                             f"data row {int(np.argmax(bad)) + 1})", "give every value in metres")
        values[c] = col
    if np.any(values["r_m"] <= 0):
        row = int(np.argmax(values["r_m"] <= 0)) + 1
        raise InputError(path, "r_m", f"non-positive radius in data row {row}",
                         "give every radius > 0 in metres")
    if "phase" in table.columns:
        names = table["phase"].astype(str).str.strip().str.lower()
        unknown = sorted(set(names) - set(CSV_PHASES))
        if unknown:
            raise InputError(path, "phase", f"unknown value {unknown[0]!r}",
                             "use matrix, aggregate, load_top or load_bottom")
        phase_names = names.to_numpy()
    else:
        phase_names = np.full(len(table), "matrix", object)
    if "cluster" in table.columns:
        cl = pd.to_numeric(table["cluster"], errors="coerce").to_numpy(float)
        if not np.all(np.isfinite(cl)) or np.any(cl != np.round(cl)) or np.any(cl < -1):
            raise InputError(path, "cluster", "values must be integers >= -1",
                             "give -1 for a free sphere, else the cluster number")
        cluster = cl.astype(np.int64)
    else:
        cluster = np.full(len(table), -1, np.int64)
    loading = np.isin(phase_names, ["load_top", "load_bottom"])
    if np.any(cluster[loading] >= 0):
        raise InputError(path, "cluster", "a loading row belongs to a cluster",
                         "give loading rows cluster -1")
    return values["x_m"], values["y_m"], values["r_m"], phase_names, cluster
