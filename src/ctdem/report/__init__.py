"""Stage 6, report: ``metrics.json... -> report.pdf, tables/*.csv, figures/*.png``.

The PDF opens with the size-effect table and its fit, then a summary of the inputs
(image, pixel size, phases, grading, material, numerics, versions) and the methods, the
figures of the earlier stages, and the paper's figures for every diameter (Figs. 5, 14,
15, 7, 8, 9, 10, 11, 12, 13, 6/16), each with axis labels in units and a caption.
:func:`run` is the stage's one entry point, in steps: read and check every input
(:mod:`.inputs`), write the tables (:mod:`.tables`), draw the figures
(:data:`.figures.FIGURES`), write the PDF and the PNGs (:mod:`.pdf`).  Every output is
written through :func:`ctdem.formats.hdf5.atomic_path`; all inputs are checked before the
first one is written, so bad input leaves no output.
"""

from __future__ import annotations

import logging
from pathlib import Path

from ctdem.formats.hdf5 import atomic_path
from ctdem.formats.outputs import claim_outputs
from ctdem.report.figures import make_figures
from ctdem.report.inputs import load_inputs
from ctdem.report.pdf import write_pdf
from ctdem.report.tables import report_tables

__all__ = ["run"]


log = logging.getLogger(__name__)


def run(metrics_paths, out_dir, config, *, sims=None, extra_figures=(), input_tables=(),
        sample=None) -> dict:
    """Stage 6: write ``report.pdf``, ``tables/*.csv`` and ``figures/*.png`` under ``out_dir``.

    Parameters
    ----------
    metrics_paths : list of path-like
        One ``metrics.json`` per specimen.
    out_dir : path-like
        Output folder.
    config : dict
        The whole validated configuration.
    sims : list of path-like, optional
        The simulations, in the order of ``metrics_paths``.
    extra_figures : list of path-like
        PNGs of the earlier stages (segmentation overlay, packing, grading).
    input_tables : list of path-like
        Small CSVs summarised on the inputs page (e.g. phase fractions).
    sample : dict, optional
        The sample description; by default read from ``config["sample"]``.

    Returns
    -------
    dict
        ``pdf`` (path), ``tables`` and ``figures`` (lists of paths), ``fit``.
    """
    out_dir = Path(out_dir)
    claim_outputs([*metrics_paths, *(sims or ()), *extra_figures, *input_tables],
                  {"-o": out_dir / "report.pdf"}, folders={"-o": out_dir})
    report = load_inputs(metrics_paths, config, sims=sims, extra_figures=extra_figures,
                         input_tables=input_tables, sample=sample)
    tables = report_tables(report)
    written_tables = _write_tables(tables, out_dir / "tables")
    figures = make_figures(report)
    pdf_path, written_figures = write_pdf(out_dir, report, tables, figures)
    log.info("%s: %d specimens, %d figures, %d tables", pdf_path, len(report.specs),
             len(written_figures), len(written_tables))
    return {"pdf": pdf_path, "tables": written_tables, "figures": written_figures,
            "fit": report.fit}


def _write_tables(tables, folder) -> list[Path]:
    """Each table as ``folder/<name>.csv``; the paths in order."""
    written = []
    for name, frame in tables.items():
        path = folder / f"{name}.csv"
        with atomic_path(path) as tmp:
            frame.to_csv(tmp, index=False)
        written.append(path)
    return written
