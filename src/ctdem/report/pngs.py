"""The report's figures as PNG files, written beside the PDF by a second process.

Drawing dominates the report's time and every figure is drawn twice, once for its PNG and once
for its PDF page.  Where the platform forks and a second CPU is free, a forked child writes
the PNGs from its copy of the figures while the parent writes the PDF; elsewhere the PNGs are
written in turn.  Either way the files are the same.
"""

from __future__ import annotations

import multiprocessing
import os
import sys

from ctdem.formats.hdf5 import atomic_path

__all__ = ["PngWriter"]


def _write(figures, paths, dpi):
    for (_name, fig, _caption), png in zip(figures, paths):
        with atomic_path(png) as tmp:
            fig.savefig(tmp, dpi=dpi, format="png")


def _child(figures, paths, dpi):
    try:
        _write(figures, paths, dpi)
    except BaseException as exc:  # the parent reports it; the child only says what failed
        print(f"ctdem report: writing the PNG figures failed: {exc}", file=sys.stderr)
        os._exit(1)


def _free_cpus() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


class PngWriter:
    """Write ``figures`` (name, Figure, caption) to ``paths`` at ``dpi``.

    Start it once every figure is drawn-ready, write the PDF, then :meth:`finish`; the
    figures must not change in between.

    Parameters
    ----------
    figures : list of (str, matplotlib.figure.Figure, str)
    paths : list of Path
        One PNG per figure.
    dpi : float
    """

    def __init__(self, figures, paths, dpi):
        self.figures, self.paths, self.dpi = figures, paths, dpi
        forks = "fork" in multiprocessing.get_all_start_methods()
        self._process = None
        if forks and _free_cpus() > 1 and len(figures) > 1:
            self._process = multiprocessing.get_context("fork").Process(
                target=_child, args=(figures, paths, dpi), daemon=True)
            self._process.start()

    def finish(self):
        """Wait for the PNGs (or write them now, without a child).

        Raises
        ------
        RuntimeError
            When the child failed (its message is on stderr).
        """
        if self._process is None:
            _write(self.figures, self.paths, self.dpi)
            return
        self._process.join()
        if self._process.exitcode != 0:
            raise RuntimeError(f"the process writing the report's PNG figures exited with "
                               f"{self._process.exitcode}")
