"""Keep Numba's on-disk cache of the solver kernels consistent with their sources.

Numba checks a cached function against the time stamp of its own source file only.  The
step loop (``_kernels_step``) compiles the law and integration kernels of two other files
into itself, so after an edit of ``_kernels_law.py`` alone it would go on running the old
law from the cache, silently; nor does it see an edit of the module-level ints a kernel
freezes in (``ctdem.dem.layout``, ``ctdem.codes``).  On import, :func:`drop_stale` hashes
the sources of every kernel module and of those constants together and, when the hash
differs from the one stored beside the cache, deletes the cached kernels of all of them,
which Numba then compiles afresh.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

__all__ = ["drop_stale"]

#: the kernel modules that compile each other's functions into themselves, and ``layout``,
#: whose ints they freeze in
MODULES = ("_kernels_contacts", "_kernels_integrate", "_kernels_law", "_kernels_loading",
           "_kernels_step", "layout")
#: sources outside this package whose ints the kernels freeze in (particle kinds, break modes)
SHARED = (Path(__file__).resolve().parent.parent / "codes.py",)
STAMP = "kernels.sha256"


def drop_stale(package_dir=None, modules=MODULES, shared=SHARED) -> bool:
    """Delete the cached kernels of ``modules`` when any of their sources, or ``shared``, changed.

    Parameters
    ----------
    package_dir : path-like, optional
        Folder of the modules (default: this package).
    modules : sequence of str
        Module names whose sources are hashed together.
    shared : sequence of path-like
        Further source files hashed with them (their cache is not Numba's to drop).

    Returns
    -------
    bool
        True when cached files were deleted (or a first stamp written).
    """
    root = Path(package_dir) if package_dir else Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for name in modules:
        digest.update((root / f"{name}.py").read_bytes())
    for path in shared:
        digest.update(Path(path).read_bytes())
    cache = root / "__pycache__"
    stamp = cache / STAMP
    try:
        if stamp.read_text().strip() == digest.hexdigest():
            return False
    except OSError:
        pass
    try:
        cache.mkdir(exist_ok=True)
        for name in modules:
            for path in list(cache.glob(f"{name}.*.nbi")) + list(cache.glob(f"{name}.*.nbc")):
                path.unlink()
        stamp.write_text(digest.hexdigest() + "\n")
    except OSError:  # a read-only install: Numba caches elsewhere or not at all
        return False
    return True
