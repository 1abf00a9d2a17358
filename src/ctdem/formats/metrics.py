"""The metrics file (``metrics.json``, with ``metrics.csv`` its flat copy; docs/file-formats.md)."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from ctdem.errors import InputError
from ctdem.formats.hdf5 import atomic_path

__all__ = ["flatten", "write_metrics", "load_metrics", "load_metrics_row"]


def _clean(value):
    """JSON-safe copy: numpy scalars to Python, tuples to lists, NaN and inf to None."""
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def flatten(metrics: dict, prefix: str = "") -> dict:
    """Scalar metrics as one flat mapping (``energy_shares_peak_elastic``); curves left out."""
    out = {}
    for key, value in metrics.items():
        name = f"{prefix}{key}"
        if key in ("curves",):
            continue
        if isinstance(value, dict):
            out.update(flatten(value, f"{name}_"))
        elif isinstance(value, (list, tuple)):
            continue
        else:
            out[name] = value
    return out


def write_metrics(metrics: dict, json_path, csv_path=None) -> tuple[Path, Path]:
    """Write ``metrics.json`` and its one-row CSV (default: same name, ``.csv``)."""
    json_path = Path(json_path)
    csv_path = Path(csv_path) if csv_path else json_path.with_suffix(".csv")
    clean = _clean(metrics)
    with atomic_path(json_path) as tmp:
        tmp.write_text(json.dumps(clean, indent=1, sort_keys=False) + "\n")
    row = flatten(clean)
    with atomic_path(csv_path) as tmp:
        with open(tmp, "w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=list(row))
            writer.writeheader()
            writer.writerow({k: ("" if v is None else v) for k, v in row.items()})
    return json_path, csv_path


def load_metrics(path) -> dict:
    """Read a ``metrics.json`` as written (``null`` stays None), with its path as ``_path``.

    Raises
    ------
    InputError
        When the file is missing, not JSON, not a JSON object, or lacks a number for ``D_mm`` or
        ``sigma_max_MPa``.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(path, None, "metrics file not found", "run `ctdem analyze` first")
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise InputError(path, None, f"not valid JSON ({exc.msg})",
                         "regenerate it with `ctdem analyze`") from None
    if not isinstance(data, dict):
        raise InputError(path, None, f"a JSON {type(data).__name__}, not an object of metrics",
                         "give the metrics.json that `ctdem analyze` wrote")
    for key in ("D_mm", "sigma_max_MPa"):
        if not isinstance(data.get(key), (int, float)):
            raise InputError(path, key, "missing or not a number",
                             "regenerate it with `ctdem analyze`")
    data["_path"] = str(path)
    return data


def load_metrics_row(path) -> dict:
    """Read a ``metrics.csv``: its one row, column name to text (an empty cell for None)."""
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    if len(rows) != 1:
        raise InputError(path, None, f"{len(rows)} rows, not one",
                         "regenerate it with `ctdem analyze`")
    return rows[0]
