"""Checks on a stage's output paths, made before the stage starts its work.

Every stage writes through :func:`ctdem.formats.hdf5.atomic_path`, so a failed stage leaves no
file that looks finished; :func:`claim_outputs` adds what atomic writes cannot give: an output
that is one of the inputs (the same file by resolved path or by inode, a hard link included)
is refused before the input is read, and so is an output that cannot be written (an existing
folder, a read-only folder, a file in the way of its folder), before hours of simulation end
in a traceback.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Iterable

from ctdem.errors import InputError

__all__ = ["claim_outputs"]


def _same_file(a: Path, b: Path) -> bool:
    if a.resolve() == b.resolve():
        return True
    try:
        return os.path.samefile(a, b)
    except OSError:  # one of them does not exist
        return False


def _nearest_existing(folder: Path) -> Path:
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    return folder


def _check_writable(path: Path, option: str) -> None:
    if path.is_dir():
        raise InputError(path, option, "is an existing folder", "give a file name")
    folder = _nearest_existing(path.parent)
    if not folder.is_dir():
        raise InputError(path, option, f"{folder} is a file, not a folder",
                         "give an output path inside a folder")
    try:  # root ignores permission bits: only a real write tells
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise InputError(path, option, f"cannot write in {folder} ({exc.strerror})",
                         "give an output path in a writable folder") from None


def _check_folder(folder: Path, option: str) -> None:
    if folder.exists() and not folder.is_dir():
        raise InputError(folder, option, "is a file, not a folder", "give a folder")
    _check_writable(folder / ".ctdem-write-check", option)


def claim_outputs(inputs: Iterable, outputs: dict, folders: dict | None = None) -> None:
    """Refuse outputs that are inputs, repeat each other or cannot be written.

    Parameters
    ----------
    inputs : iterable of path-like
        The files the stage reads (``None`` entries are skipped).
    outputs : dict of str to path-like
        The files the stage writes, keyed by the option or field that names each (``"-o"``,
        ``"--report"``); ``None`` values are skipped.
    folders : dict of str to path-like, optional
        Output folders (a stage that writes many files into one), keyed the same way: each
        must be a folder or not exist yet, and be writable.

    Raises
    ------
    InputError
        Naming the output, the option and the fix.

    Examples
    --------
    >>> claim_outputs(["in.pgm"], {"-o": "in.pgm"})
    Traceback (most recent call last):
    ...
    ctdem.errors.InputError: in.pgm: -o: is the input in.pgm; give another output path
    """
    sources = [Path(p) for p in inputs if p is not None]
    claimed = []
    for option, out in outputs.items():
        if out is None:
            continue
        out = Path(out)
        for source in sources:
            if _same_file(out, source):
                raise InputError(out, option, f"is the input {source}",
                                 "give another output path")
        for other_option, other in claimed:
            if _same_file(out, other):
                raise InputError(out, option, f"is also the output of {other_option}",
                                 "give each output its own path")
        _check_writable(out, option)
        claimed.append((option, out))
    for option, folder in (folders or {}).items():
        _check_folder(Path(folder), option)
