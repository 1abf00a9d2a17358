"""The pages of the PDF report: summary, tables, text and figure pages."""

from __future__ import annotations

import collections
import datetime as _dt
import logging
import math
import textwrap
from pathlib import Path

import matplotlib
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from ctdem.errors import InputError  # noqa: E402
from ctdem.formats.metrics import load_metrics  # noqa: E402
from ctdem.formats.sim import load_sim  # noqa: E402
from ctdem.report import figures as rf  # noqa: E402
from ctdem.report import tables as rt  # noqa: E402
from ctdem.report.sizeeffect import fit_size_effect  # noqa: E402

__all__ = ["EXTRA_CAPTIONS", "load_specimens", "read_experiments", "speed_figures"]


matplotlib.use("Agg")


log = logging.getLogger(__name__)


EXTRA_CAPTIONS = {
    "overlay": "Segmentation of the CT slice (stage segment): the phase map (void, cement "
               "matrix, aggregate) drawn over the bias-corrected grey image.",
    "assembly": "Packing (stage pack): aggregates as rigid clusters of spheres filling each "
                "grain's shape, cement-matrix spheres filling the rest, macro-voids left empty.",
    "grading": "Grading of the packing (stage pack): cumulative size distribution of the "
               "matrix spheres and of the aggregates against the target.",
}


PAGE = (8.27, 11.69)  # A4 portrait, inches


def _labels(D_values):
    """``D50`` per specimen (D rounded to mm, or to 0.1 mm below 10 mm); ``D50_2`` for the
    second specimen of the same label (replicates, seeds)."""
    bases = [f"D{D:.0f}" if D >= 10 else f"D{D:.1f}" for D in D_values]
    counts = collections.Counter(bases)
    seen = collections.Counter()
    labels = []
    for base in bases:
        seen[base] += 1
        labels.append(base if counts[base] == 1 else f"{base}_{seen[base]}")
    return labels


def load_specimens(metrics_paths, sims=None):
    """Read every metrics file and, where it can be found, its simulation.

    Parameters
    ----------
    metrics_paths : list of path-like
    sims : list of path-like, optional
        The simulations in the same order; by default each metrics file's ``sim_file``
        (relative to it), or ``sim.h5`` beside it.

    Returns
    -------
    list of report_figures.Specimen
        Sorted by D.

    Raises
    ------
    InputError
        For a missing or malformed metrics file, a ``sims`` list of another length, or a
        given simulation that cannot be read.
    """
    if not metrics_paths:
        raise InputError(None, "METRICS", "no metrics file given",
                         "pass one metrics.json per specimen")
    metrics = [load_metrics(p) for p in metrics_paths]
    if sims is not None and len(sims) != len(metrics):
        raise InputError(None, "--sims", f"{len(sims)} simulations for {len(metrics)} metrics",
                         "give one sim.h5 per metrics.json, in the same order")
    specs = []
    for k, m in enumerate(metrics):
        if sims is not None:
            sim = load_sim(sims[k])
        else:
            base = Path(m["_path"]).parent
            candidates = [base / m["sim_file"]] if m.get("sim_file") else []
            candidates.append(base / "sim.h5")
            path = next((c for c in candidates if c.is_file()), None)
            sim = load_sim(path) if path is not None else None
            if sim is None:
                log.warning("%s: simulation not found; its maps and series are left out",
                            m["_path"])
        specs.append(rf.Specimen("", m, sim))
    specs.sort(key=lambda s: s.D_mm)
    for spec, label in zip(specs, _labels([s.D_mm for s in specs])):
        spec.label = label
    return specs


def read_experiments(path):
    """Measured strengths: a CSV with columns ``D_mm`` and ``sigma_MPa``."""
    path = Path(path)
    if not path.is_file():
        raise InputError(path, "report.experiments_csv", "file not found",
                         "give a CSV of D_mm, sigma_MPa or set report.experiments_csv: null")
    try:
        table = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(path, None, f"not a readable CSV ({exc.__class__.__name__})",
                         "write columns D_mm, sigma_MPa") from None
    for col in ("D_mm", "sigma_MPa"):
        if col not in table.columns:
            raise InputError(path, col, "column missing", "write columns D_mm, sigma_MPa")
        if not pd.api.types.is_numeric_dtype(table[col]) or not np.all(table[col] > 0):
            raise InputError(path, col, "not all positive numbers", "give D in mm and sigma in MPa")
    return table


def speed_figures(speed_csv) -> list[Path]:
    """The Pareto figures of the speed/accuracy study beside its table.

    ``benchmarks/trade`` writes ``figures/pareto_<metric>.png`` next to
    ``speed_accuracy.csv``; the report puts each on a page after the table.
    """
    if not speed_csv:
        return []
    return sorted((Path(speed_csv).parent / "figures").glob("pareto_*.png"))


def _read_csv(path, field):
    path = Path(path)
    if not path.is_file():
        raise InputError(path, field, "file not found", f"give an existing CSV or set {field}: null")
    try:
        return pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(path, field, f"not a readable CSV ({exc.__class__.__name__})",
                         "write a CSV with a header row") from None


def _fit(specs, model):
    D = [s.D_mm for s in specs]
    if len(set(D)) < 2:
        log.warning("one diameter only: no size-effect fit")
        return None
    return fit_size_effect(D, [s.metrics["sigma_max_MPa"] for s in specs], model=model)


def _fmt(value):
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return f"{int(value)}"
    if isinstance(value, (float, np.floating)):
        if not math.isfinite(value):
            return "n/a"
        return f"{value:.4g}"
    return "n/a" if value is None else str(value)


_UNIT_SUFFIXES = (("_percent", "%"), ("_MPa", "MPa"), ("_um", "um"), ("_mm", "mm"),
                  ("_deg", "deg"), ("_N", "N"), ("_J", "J"), ("_s", "s"))


def display_name(column: str) -> str:
    """``sigma_max_MPa`` -> ``sigma_max [MPa]`` for the tables of the PDF."""
    for suffix, unit in _UNIT_SUFFIXES:
        if column.endswith(suffix):
            return f"{column[:-len(suffix)]} [{unit}]"
    return column


def _table_on(ax, frame: pd.DataFrame, transpose=False, fontsize=7.5, col_width=None):
    ax.axis("off")
    if frame.empty:
        ax.text(0, 1, "(no rows)", va="top")
        return
    if transpose:
        body = [[_fmt(v) for v in frame[c]] for c in frame.columns[1:]]
        rows = [display_name(c) for c in frame.columns[1:]]
        cols = [str(v) for v in frame.iloc[:, 0]]
    else:
        body = [[_fmt(v) for v in r] for r in frame.itertuples(index=False)]
        rows, cols = None, list(frame.columns)
    table = ax.table(cellText=body, rowLabels=rows, colLabels=cols, loc="upper center",
                     cellLoc="center", colWidths=col_width)
    table.auto_set_font_size(False)
    table.set_fontsize(fontsize)
    table.scale(1.0, 1.25)


def _page_summary(pdf, specs, fit, title):
    fig = plt.figure(figsize=PAGE)
    fig.text(0.5, 0.965, title, ha="center", fontsize=15, weight="bold")
    fig.text(0.5, 0.945, f"ctdem size-effect report, {_dt.date.today().isoformat()}",
             ha="center", fontsize=9)
    table = rt.size_effect_table(specs).drop(columns=["D_mm"])
    n = len(specs)
    ax = fig.add_axes([0.36, 0.45, 0.6, 0.47])
    _table_on(ax, table, transpose=True, fontsize=7.5 if n <= 4 else 6,
              col_width=[min(0.9 / n, 0.25)] * n)
    ax2 = fig.add_axes([0.1, 0.22, 0.85, 0.15])
    fig.text(0.1, 0.385, "Size-effect law sigma_N = B f_t / sqrt(1 + D/D0) + sigma_r",
             fontsize=10, weight="bold")
    fig.text(0.1, 0.372, "least squares; standard errors from the covariance (n/a: exactly "
             "determined or fixed)", fontsize=8)
    if fit is None:
        ax2.axis("off")
        ax2.text(0, 0.8, "No fit: fewer than two diameters.", fontsize=9)
    else:
        _table_on(ax2, rt.fit_table(fit), fontsize=8)
    notes = ("sigma_max = 2 P_max / (pi D L); v/D and CMOD at the peak; alpha: angle to the "
             "horizontal of the initial softening branch of sigma [MPa] against CMOD/D; FPZ width "
             "from the jump of the horizontal displacement at mid-height (bond band: the broken "
             "bonds' spread, a cross-check); energy shares as % of the external work W at the "
             "peak. Tables: tables/*.csv; figures: figures/*.png.")
    fig.text(0.1, 0.06, textwrap.fill(notes, 105), fontsize=8, va="bottom")
    pdf.savefig(fig)
    plt.close(fig)


def _text_pages(pdf, title, lines, per_page=78):
    for start in range(0, max(len(lines), 1), per_page):
        fig = plt.figure(figsize=PAGE)
        fig.text(0.06, 0.965, title + (" (continued)" if start else ""), fontsize=13,
                 weight="bold", va="top")
        fig.text(0.06, 0.935, "\n".join(lines[start:start + per_page]), fontsize=7.2,
                 family="monospace", va="top")
        pdf.savefig(fig)
        plt.close(fig)


def _input_lines(inputs: pd.DataFrame, input_tables) -> list[str]:
    lines = []
    headings = {"sample": "Image and sample", "segment": "Segmentation",
                "pack": "Packing (phases, grading)", "specimen": "Specimens",
                "material": "Material", "dem": "Numerics", "analysis": "Analysis",
                "report": "Report", "runs": "Runs", "versions": "Versions"}
    for section, group in inputs.groupby("section", sort=False):
        lines.append("")
        lines.append(headings.get(section, section))
        if group.empty:
            lines.append("  (defaults)")
        for key, value in zip(group["key"], group["value"]):
            text = f"  {key}: {value}"
            lines.extend(textwrap.wrap(text, 118, subsequent_indent="      ") or [text])
    for path in input_tables:
        lines.append("")
        lines.append(f"Table {Path(path).name}")
        frame = pd.read_csv(path)
        lines.extend("  " + ln for ln in frame.head(25).to_string(index=False).splitlines())
    return lines


METHODS = """\
Strength. sigma = 2 P / (pi D L), P the force on the top loading body, L the out-of-plane
length (analysis.thickness_mm, else the specimen's thickness_m). The peak is the sample of
largest P; v/D and CMOD are read there.

Brittleness angle alpha. Least-squares line through the post-peak samples of sigma [MPa]
against CMOD/D (per mille unless analysis.alpha_cmod_unit says percent) whose stress lies
between analysis.alpha_upper and analysis.alpha_lower times sigma_max (default 0.9 and 0.6),
up to the first sample below the lower bound; alpha = atan(-slope) in degrees: 0 = plateau,
90 = vertical drop (a chord from the peak when fewer than two samples fall in the window).
Snap-back: after the peak, v falls back by more than analysis.snap_back_tolerance of the
largest v while CMOD grows.

FPZ width. Particles in the mid-height strip |y| < fpz_strip_mm/2 (central 90 % of the chord);
ux fitted by least squares as a + b x + c y + J ramp((x - xc)/w), the ramp rising linearly
over the width w; xc and w searched on a grid of fpz_bin_mm, then ten times finer. w is the
FPZ width when J > 0 and the ramp explains at least fpz_threshold of the non-uniform variance.
Cross-check: the q..1-q spread of the broken bonds' midpoints in the strip / (1 - 2q).
Crack opening and sliding: the jumps J of ux and uy across the same zone at each state.

Energy. Terms of /series/energy (J): W = sum P dv; elastic normal and tangential; friction
(plastic dissipation D_p); kinetic; numerical damping D_n; removed bonds (tensile, shear);
residual = W - internal. Shares are fractions of W. Absorbed = internal energy of the band
|x| < band_width/2 (4 mm by default), released = that of the rest. Figures normalise by
0.25 pi D^2.

Bonds and contacts. Bonds broken up to the step of the peak and after it, by kind (matrix:
matrix-matrix, ITZ: aggregate-matrix) and mode (tension, shear). Coordination number
2 contacts / particles. Strong forces: compressive (tensile) normal forces above
analysis.strong_force_fraction of the largest compressive (tensile) one, as the paper's
text defines them; the share above the mean force (its Fig. 12 caption) is given beside
them. Contacts with the loading bodies are left out.

Size effect. sigma_N = B f_t / sqrt(1 + D/D0) + sigma_r by nonlinear least squares; the
residual term sigma_r (the large-size asymptote) from 4 diameters on (report.size_effect_model).
"""


def _image_page(pdf, path, caption):
    image = mpimg.imread(path)
    wide = image.shape[1] > image.shape[0]
    fig = plt.figure(figsize=PAGE[::-1] if wide else PAGE)  # landscape for a wide image
    ax = fig.add_axes([0.04, 0.14, 0.92, 0.8] if wide else [0.06, 0.2, 0.88, 0.74])
    ax.imshow(image)
    ax.axis("off")
    ax.set_title(Path(path).name, fontsize=10)
    rf.add_caption(fig, caption)
    pdf.savefig(fig)
    plt.close(fig)
