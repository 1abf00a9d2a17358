"""HDF5 files of ctdem: SI units and provenance in attributes, atomic writes.

Every dataset a stage writes carries a ``units`` attribute (``"m"``, ``"N"``,
``"J"``, ``"kg"``, ``"kg m^2"``, ``"1"`` for dimensionless, ``"label"`` for
integer codes).  The root group carries the provenance: ``ctdem_version``,
``created_utc``, ``inputs`` (a JSON map of input file name to SHA-256) and
``parameters`` (the JSON of the configuration the stage used).

Writes go to a temporary name in the same folder and are renamed only when the
file is complete, so an interrupted stage never leaves a file that looks
finished.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import hashlib
import json
import os
from pathlib import Path
from typing import Iterable, Iterator, Mapping, NamedTuple

import h5py
import numpy as np

from ctdem import __version__
from ctdem.errors import InputError

__all__ = [
    "Dataset",
    "table_units",
    "dataset_shape",
    "open_h5",
    "atomic_path",
    "file_sha256",
    "provenance",
    "write_h5",
    "read_datasets",
    "read_attrs",
    "require_file",
]


class Dataset(NamedTuple):
    """One dataset of a file format's table: what its writer writes and its reader checks.

    Attributes
    ----------
    name : str
        Path inside the file (``"particles/x"``).
    dtype : str
        The numpy dtype it is stored in (``"float64"``, ``"uint8"``, ...).
    unit : str
        Its ``units`` attribute (``"m"``, ``"kg"``, ``"1"``, ``"label"`` for integer codes).
    required : bool
        Whether the reader needs it (an optional one is written but not read back).
    """

    name: str
    dtype: str
    unit: str
    required: bool = True


def table_units(table: Iterable[Dataset], labels: bool = True) -> dict:
    """The ``units`` each required dataset of ``table`` must carry, by name.

    Parameters
    ----------
    table : iterable of Dataset
    labels : bool
        Include the datasets of unit ``"label"`` (integer codes); ``False`` checks only the
        physical units, for readers that accept files written by hand.
    """
    return {d.name: d.unit for d in table if d.required and (labels or d.unit != "label")}


def file_sha256(path, chunk_bytes=1 << 20):
    """SHA-256 hex digest of a file's bytes.

    Remembered for the file's resolved path, size and modification time, so that the slices
    of one stack (``ctdem segment --slices``) hash a 10 GB scan once, not once each."""
    stat = os.stat(path)
    key = (os.path.realpath(path), stat.st_size, stat.st_mtime_ns)
    if key not in _HASHES:
        digest = hashlib.sha256()
        with open(path, "rb") as handle:
            for block in iter(lambda: handle.read(chunk_bytes), b""):
                digest.update(block)
        _HASHES[key] = digest.hexdigest()
    return _HASHES[key]


_HASHES = {}
"""The digests :func:`file_sha256` has computed, by (real path, size, mtime in ns)."""


def provenance(inputs: Iterable = (), parameters: Mapping | None = None) -> dict:
    """Provenance attributes for an output file.

    Parameters
    ----------
    inputs : iterable of path-like
        Files the output was made from; each is hashed.
    parameters : mapping, optional
        The configuration used; stored as JSON.

    Returns
    -------
    dict
        ``ctdem_version``, ``created_utc``, ``inputs`` (JSON), ``parameters`` (JSON).
    """
    hashes = {os.fspath(p): file_sha256(p) for p in inputs}
    return {
        "ctdem_version": __version__,
        "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "inputs": json.dumps(hashes, sort_keys=True),
        "parameters": json.dumps(parameters or {}, sort_keys=True, default=_json_default),
    }


def _json_default(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


@contextlib.contextmanager
def atomic_path(path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it to ``path`` on success.

    On any exception the temporary file is removed and ``path`` is left as it was.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "out.txt"
    >>> with atomic_path(target) as tmp:
    ...     _ = tmp.write_text("done")
    >>> target.read_text()
    'done'
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def write_h5(
    path,
    datasets: Mapping[str, tuple[np.ndarray, str]],
    attrs: Mapping | None = None,
    inputs: Iterable = (),
    parameters: Mapping | None = None,
    compression: str | None = "gzip",
) -> Path:
    """Write datasets with units and provenance to an HDF5 file, atomically.

    Parameters
    ----------
    path : path-like
        Output file.
    datasets : mapping of str to (ndarray, str)
        Dataset path inside the file (``"particles/x"``) to ``(array, units)``.
    attrs : mapping, optional
        Root attributes, or group attributes with keys ``"group/name"``; values in SI.
    inputs, parameters
        Passed to :func:`provenance`.
    compression : str or None
        h5py compression filter for arrays of more than 1024 elements.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    path = Path(path)
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as h5:
            for key, value in provenance(inputs, parameters).items():
                h5.attrs[key] = value
            for name, (array, units) in datasets.items():
                array = np.asarray(array)
                options = {}
                if compression and array.size > 1024:
                    options = {"compression": compression, "shuffle": True}
                dset = h5.create_dataset(name, data=array, **options)
                dset.attrs["units"] = units
            for key, value in (attrs or {}).items():
                group, _, name = key.rpartition("/")
                target = h5.require_group(group) if group else h5
                target.attrs[name] = value
    return path


def open_h5(path, expected: str = "a file written by ctdem") -> h5py.File:
    """Open an existing HDF5 file for reading, or raise :class:`InputError` naming it.

    ``expected`` is what the fix asks for (``"a sim.h5 written by ctdem"``).
    """
    path = require_file(path)
    try:
        return h5py.File(path, "r")
    except OSError:
        raise InputError(path, None, "not an HDF5 file", f"give {expected}") from None


def require_file(path) -> Path:
    """Return ``Path(path)`` or raise :class:`InputError` if it is not a readable file."""
    path = Path(path)
    if not path.is_file():
        raise InputError(path, None, "file not found", "check the path")
    return path


def read_datasets(path, names: Iterable[str], units: Mapping[str, str] | None = None) -> dict:
    """Read datasets, checking that they exist and carry the expected units.

    Parameters
    ----------
    path : path-like
        An HDF5 file written by ctdem (or by hand, with ``units`` attributes).
    names : iterable of str
        Dataset paths to read.
    units : mapping of str to str, optional
        Expected ``units`` attribute per dataset name.

    Returns
    -------
    dict of str to ndarray

    Raises
    ------
    InputError
        If the file is not HDF5, a dataset is missing, or its units differ.
    """
    units = units or {}
    out = {}
    with open_h5(path) as h5:
        for name in names:
            if name not in h5:
                raise InputError(path, f"/{name.lstrip('/')}", "dataset missing",
                                 "regenerate the file with the stage that writes it")
            dset = h5[name]
            if name in units:
                found = dset.attrs.get("units")
                if isinstance(found, bytes):
                    found = found.decode()
                if found != units[name]:
                    raise InputError(path, f"/{name.lstrip('/')}",
                                     f"units are {found!r}, expected {units[name]!r}",
                                     "store the dataset in SI with a 'units' attribute")
            out[name] = dset[()]
    return out


def dataset_shape(path, name: str) -> tuple:
    """The shape of one dataset, without reading its data (the checks of :func:`read_datasets`).

    Raises
    ------
    InputError
        If the file is not HDF5 or the dataset is missing.
    """
    with open_h5(path) as h5:
        if name not in h5:
            raise InputError(path, f"/{name.lstrip('/')}", "dataset missing",
                             "regenerate the file with the stage that writes it")
        return tuple(h5[name].shape)


def read_attrs(path, group: str = "/") -> dict:
    """Attributes of a group of an HDF5 file, as plain Python values."""
    with open_h5(path) as h5:
        if group not in h5:
            raise InputError(path, group, "group missing", "regenerate the file")
        return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in h5[group].attrs.items()}
