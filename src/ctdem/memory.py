"""Memory a stage will need, checked against what the machine has before the stage allocates.

Each stage predicts its own need from what it is about to build (pack: the spheres a grading
puts in an area; cut and import: the spheres of the specimen; simulate:
:func:`predict_memory_bytes`, here and not in the solver so that the workflow's cost model,
:mod:`ctdem.costs`, calls it while Snakemake parses the DAG without importing Numba), and :func:`check_fits` refuses, as a one-line
:class:`~ctdem.errors.InputError`, a need above the memory available, instead of a
``MemoryError`` traceback after minutes of work.
"""

from __future__ import annotations

import os

from ctdem.errors import InputError

__all__ = ["available_bytes", "check_fits", "predict_memory_bytes", "largest_particles", "GIB"]

GIB = 2**30

#: Bytes of one particle: 11 state fields, scene arrays (x, y, r, m, I, kind, mat, phase,
#: cluster), list pointers and the cell grid, all int64/float64.
BYTES_PER_PARTICLE = 8 * 32
#: Bytes of one interaction (about 24 float64/int64 arrays of the list) and of one bond
#: (10 arrays), times the interactions and bonds per particle of a dense 2-D packing with
#: its skin (at most 4 and 3.5).
BYTES_PER_INTERACTION = 8 * 26
BYTES_PER_BOND = 8 * 11
INTERACTIONS_PER_PARTICLE = 4.0
BONDS_PER_PARTICLE = 3.5
#: Snapshots (peak, 0.8 P_max before and after, end) keep ~8 particle and ~5 contact arrays.
SNAPSHOTS = 4
#: Numba and NumPy working copies made while the list is rebuilt.
WORKING_FACTOR = 1.5
#: The interpreter, NumPy, Numba and the compiled kernels.
BASE_BYTES = 300 * 2**20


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


def predict_memory_bytes(n_particles, *, n_rows=2000, n_clusters=0) -> int:
    """Memory a run of ``n_particles`` will use at most (bytes), before it starts.

    Parameters
    ----------
    n_particles : int
        Particles of the scene (loading bodies included).
    n_rows : int
        Rows of the time series that will be kept (about 50 values each).
    n_clusters : int
        Rigid clusters.

    Returns
    -------
    int
    """
    n = int(n_particles)
    per = (BYTES_PER_PARTICLE + INTERACTIONS_PER_PARTICLE * BYTES_PER_INTERACTION
           + BONDS_PER_PARTICLE * BYTES_PER_BOND)
    snaps = SNAPSHOTS * 8 * (8 * n + 5 * INTERACTIONS_PER_PARTICLE * n)
    series = 8 * 50 * int(n_rows)
    return int(BASE_BYTES + WORKING_FACTOR * per * n + snaps + series + 8 * 16 * n_clusters)


def largest_particles(memory_bytes, *, n_rows=2000) -> int:
    """The most particles whose predicted memory (:func:`predict_memory_bytes`) fits.

    Parameters
    ----------
    memory_bytes : int
        Memory that may be used.
    n_rows : int
        Rows of the time series.

    Returns
    -------
    int
        0 when not even the interpreter's share fits.
    """
    lo, hi = 0, 1
    while predict_memory_bytes(hi, n_rows=n_rows) <= memory_bytes:
        hi *= 2
        if hi > 2**50:
            break
    if predict_memory_bytes(0, n_rows=n_rows) > memory_bytes:
        return 0
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if predict_memory_bytes(mid, n_rows=n_rows) <= memory_bytes:
            lo = mid
        else:
            hi = mid
    return lo
