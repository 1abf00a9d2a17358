"""Stage 6, report: ``metrics.json... -> report.pdf, tables/*.csv, figures/*.png``.

The PDF opens with the size-effect table and its fit, then a summary of the inputs
(image, pixel size, phases, grading, material, numerics, versions) and the methods, the
figures of the earlier stages, and the paper's figures for every diameter (Figs. 5, 14,
15, 7, 8, 9, 10, 11, 12, 13, 6/16), each with axis labels in units and a caption.
Every output is written through :func:`ctdem.formats.hdf5.atomic_path`; all inputs are checked
before the first one is written, so bad input leaves no output.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.backends.backend_pdf import PdfPages  # noqa: E402

from ctdem.errors import InputError  # noqa: E402
from ctdem.formats.hdf5 import atomic_path  # noqa: E402
from ctdem.report import figures as rf  # noqa: E402
from ctdem.report import maps as rm  # noqa: E402
from ctdem.report import tables as rt  # noqa: E402
from ctdem.report.pdf import (
    EXTRA_CAPTIONS,
    METHODS,
    _fit,
    _image_page,
    _input_lines,
    _page_summary,
    _read_csv,
    _text_pages,
    load_specimens,
    read_experiments,
    speed_figures,
)

__all__ = ["make_report"]


log = logging.getLogger(__name__)


def make_report(metrics_paths, out_dir, config, sims=None, extra_figures=(), input_tables=(),
                sample=None):
    """Write ``report.pdf``, ``tables/*.csv`` and ``figures/*.png`` under ``out_dir``.

    Parameters
    ----------
    metrics_paths : list of path-like
        One ``metrics.json`` per specimen.
    out_dir : path-like
        Output folder.
    config : dict
        The validated configuration.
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
    options = config["report"]
    specs = load_specimens(metrics_paths, sims)
    experiments = None
    if options.get("experiments_csv"):
        experiments = read_experiments(options["experiments_csv"])
    speed = None
    if options.get("speed_accuracy_csv"):
        speed = _read_csv(options["speed_accuracy_csv"], "report.speed_accuracy_csv")
    for path in (*extra_figures, *input_tables):
        if not Path(path).is_file():
            raise InputError(path, None, "file not found", "check the path given to the report")
    if sample is None:
        try:
            from ctdem.config import load_sample

            sample = load_sample(config["sample"])
        except InputError as exc:
            log.warning("no sample description for the inputs page: %s", exc)
            sample = {}
    fit = _fit(specs, options["size_effect_model"])
    out_dir = Path(out_dir)
    fraction = config["analysis"]["strong_force_fraction"]

    tables = {"size_effect": rt.size_effect_table(specs), "size_effect_fit": rt.fit_table(fit),
              "energy": rt.energy_table(specs), "contacts": rt.contacts_table(specs),
              "numerics": rt.numerics_table(specs),
              "inputs": rt.inputs_table(sample, config, specs)}
    if speed is not None:
        tables["speed_accuracy"] = speed
    for spec in specs:
        tables[f"curves_{spec.label}"] = rt.curves_table(spec)
    written_tables = []
    for name, frame in tables.items():
        path = out_dir / "tables" / f"{name}.csv"
        with atomic_path(path) as tmp:
            frame.to_csv(tmp, index=False)
        written_tables.append(path)

    figures = []
    figures += rf.fig_sigma_vd(specs)
    figures += rf.fig_p_cmod(specs)
    figures += rf.fig_size_effect(specs, fit, experiments)
    figures += rf.fig_energy(specs)
    figures += rf.fig_energy_split(specs)
    figures += rf.fig_broken_bonds(specs)
    for spec in specs:
        figures += rm.fig_broken_map(spec)
    figures += rf.fig_coordination(specs)
    for spec in specs:
        figures += rm.fig_force_network(spec, fraction)
    figures += rf.fig_crack_displacements(specs)
    for spec in specs:
        figures += rm.fig_deformed(spec, options.get("magnification"))

    written_figures = []
    dpi = options["dpi"]
    pdf_path = out_dir / "report.pdf"
    title = f"Size effect in the Brazilian test: {sample.get('name', 'specimens')}"
    with atomic_path(pdf_path) as tmp_pdf:
        with PdfPages(tmp_pdf) as pdf:
            _page_summary(pdf, specs, fit, title)
            _text_pages(pdf, "Inputs", _input_lines(tables["inputs"], input_tables))
            _text_pages(pdf, "Methods", METHODS.splitlines())
            _text_pages(pdf, "Speed and accuracy of the runs",
                        rt.numerics_table(specs).T.to_string(header=False).splitlines())
            if speed is not None:
                _text_pages(pdf, "Speed and accuracy of the numerical knobs (benchmarks)",
                            speed.to_string(index=False).splitlines())
                for path in speed_figures(options["speed_accuracy_csv"]):
                    metric = path.stem[len("pareto_"):]
                    _image_page(pdf, path, f"Speed against accuracy of the numerical knobs "
                                f"({metric}): for each setting, |mean error| + standard error "
                                "over the seeds against the mean wall time, CT and random "
                                "discs; dashed, the Pareto fronts (benchmarks/trade).")
            for path in extra_figures:
                caption = EXTRA_CAPTIONS.get(Path(path).stem, f"Figure of an earlier stage: "
                                             f"{Path(path).name}.")
                _image_page(pdf, path, caption)
            for name, fig, _caption in figures:
                png = out_dir / "figures" / f"{name}.png"
                with atomic_path(png) as tmp:
                    fig.savefig(tmp, dpi=dpi, format="png")
                written_figures.append(png)
                pdf.savefig(fig, dpi=dpi)  # the resolution of the rasterized particle maps
                plt.close(fig)
            info = pdf.infodict()
            info["Title"] = title
            info["Subject"] = json.dumps([s.label for s in specs])
    log.info("%s: %d specimens, %d figures, %d tables", pdf_path, len(specs),
             len(written_figures), len(written_tables))
    return {"pdf": pdf_path, "tables": written_tables, "figures": written_figures, "fit": fit}
