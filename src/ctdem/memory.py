"""Memory a stage will need, checked against what the machine has before the stage allocates.

Each stage predicts its own need from what it is about to build (pack: the spheres a grading
puts in an area; cut and import: the spheres of the specimen; simulate:
:func:`ctdem.dem.guard.predict_memory_bytes`), and :func:`check_fits` refuses, as a one-line
:class:`~ctdem.errors.InputError`, a need above the memory available, instead of a
``MemoryError`` traceback after minutes of work.
"""

from __future__ import annotations

import os

from ctdem.errors import InputError

__all__ = ["available_bytes", "check_fits", "GIB"]

GIB = 2**30


def available_bytes() -> int:
    """Physical memory available now (``MemAvailable`` of /proc/meminfo, or total RAM)."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    try:
        return int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        return 2**62


def check_fits(need_bytes: float, *, source, field: str, what: str, fix: str,
               limit_bytes: float | None = None) -> None:
    """Refuse a predicted need above the memory available (or ``limit_bytes``).

    Parameters
    ----------
    need_bytes : float
        The predicted peak memory, bytes.
    source, field : str or path-like
        The file and the field that make the need what it is (for the message).
    what : str
        What would be built, e.g. ``"2.1e+11 spheres"``.
    fix : str
        What to change.
    limit_bytes : float, optional
        The limit; by default :func:`available_bytes`.

    Raises
    ------
    InputError
        When ``need_bytes`` exceeds the limit.

    Examples
    --------
    >>> check_fits(2 * GIB, source="p.h5", field="pixel_size_m", what="1e9 spheres",
    ...            fix="check it", limit_bytes=GIB)
    Traceback (most recent call last):
    ...
    ctdem.errors.InputError: p.h5: pixel_size_m: 1e9 spheres need 2 GiB of memory, 1 GiB ...
    """
    limit = available_bytes() if limit_bytes is None else limit_bytes
    if need_bytes > limit:
        raise InputError(source, field, f"{what} need {need_bytes / GIB:.3g} GiB of memory, "
                         f"{limit / GIB:.3g} GiB available", fix)
