"""The PDF report (:func:`write_pdf`) and its pages: summary, text, tables and figures."""

from __future__ import annotations

import datetime as _dt
import json
import math
import textwrap
from pathlib import Path

import matplotlib
import matplotlib.image as mpimg
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.backends.backend_pdf import PdfPages

from ctdem.analysis import failure
from ctdem.analysis.completeness import SERIES_FALL_FRACTION, STOP_CLIMB_BACK, STOP_CMOD_CAP
from ctdem.formats.hdf5 import atomic_path
from ctdem.formats.speed_accuracy import pareto_metric
from ctdem.report.canvas import add_caption
from ctdem.report.pngs import PngWriter
from ctdem.report.sizeeffect import size_effect_sentence

__all__ = ["EXTRA_CAPTIONS", "FAILURE_METHOD", "METHODS", "PAGE", "write_pdf", "summary_page",
           "text_pages", "input_lines", "image_page", "display_name", "statistics_display",
           "replicates_page"]


matplotlib.use("Agg")


EXTRA_CAPTIONS = {
    "overlay": "Segmentation of the CT slice (stage segment): the phase map (void, cement "
               "matrix, aggregate) drawn over the bias-corrected grey image.",
    "assembly": "Packing (stage pack): aggregates as rigid clusters of spheres filling each "
                "grain's shape, cement-matrix spheres filling the rest, macro-voids left empty.",
    "grading": "Grading of the packing (stage pack): cumulative size distribution of the "
               "matrix spheres and of the aggregates against the target.",
}


#: the bond capacity rules that are not the paper's T min(R)^2 (material.bond_capacity), each
#: flagged on the first page with its law
CAPACITY_LAWS = {"radius_length": "T min(R) L and C min(R) L",
                 "radius_mean_squared": "T Rm^2 and C Rm^2 (Rm the two spheres' mean radius)"}
PAGE = (8.27, 11.69)  # A4 portrait, inches
#: the height of one line of the first page's bold sentence, as a fraction of the page
#: the footnotes under the size-effect table that fit above the fit's heading, and the
#: height of one line of them (fontsize 8)
FOOTNOTE_LINES, FOOTNOTE_LINE = 3, 0.0125
SENTENCE_LINE = 0.017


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


def statistics_display(table: pd.DataFrame) -> pd.DataFrame:
    """The size-effect statistics table (:func:`ctdem.report.tables.
    size_effect_statistics_table`) as the first page shows it: per quantity the rows n,
    mean, sd, se and the 95 % CI as ``low to high``; ``n = 1: no scatter`` where a
    diameter has one replicate."""
    diameters = [c for c in table.columns if c not in ("quantity", "statistic")]
    header = {c: f"D = {c[1:-3]} mm" for c in diameters}
    rows = []
    for quantity, group in table.groupby("quantity", sort=False):
        by = group.set_index("statistic")
        if quantity == "specimens":
            rows.append({"": "specimens (fitted)", **{header[c]: _fmt(by.loc["n", c])
                                                      for c in diameters}})
            continue
        name = display_name(quantity)
        for k, statistic in enumerate(("n", "mean", "sd / se", "95 % CI")):
            row = {"": f"{name}: n" if k == 0 else statistic}
            for c in diameters:
                n = by.loc["n", c]
                if statistic == "95 % CI":
                    cell = (f"{_fmt(by.loc['ci95_low', c])} to {_fmt(by.loc['ci95_high', c])}"
                            if n >= 2 else "n/a")
                elif statistic == "sd / se":
                    cell = (f"{_fmt(by.loc['sd', c])} / {_fmt(by.loc['se', c])}" if n != 1
                            else "n = 1: no scatter")
                else:
                    cell = _fmt(by.loc[statistic, c])
                row[header[c]] = cell
            rows.append(row)
    return pd.DataFrame(rows).rename(columns={"": "statistic"})


def summary_page(pdf, report, tables, title):
    """The first page: the sentence on the size effect, the size-effect table (the
    statistics of the fitted replicates, one column per diameter), the fit with its
    bootstrap intervals, the specimens left out (incomplete or of another failure mode,
    flagged ``*``) and why, notes."""
    fig = plt.figure(figsize=PAGE)
    fig.text(0.5, 0.965, title, ha="center", fontsize=15, weight="bold")
    fig.text(0.5, 0.945, f"ctdem size-effect report, {_dt.date.today().isoformat()}",
             ha="center", fontsize=9)
    sentence = textwrap.fill(size_effect_sentence(report.fit, report.fit_note), 95)
    fig.text(0.5, 0.925, sentence, ha="center", va="top", fontsize=10.5, weight="bold")
    below = SENTENCE_LINE * (sentence.count("\n"))  # a longer sentence moves the table down
    footnotes = []
    if report.incomplete:
        flagged = "; ".join(f"{s.label} *: {s.completeness['stop_reason']}"
                            for s in report.incomplete)
        footnotes.append(f"* incomplete: the run ended before its stop criterion ({flagged}), "
                         "so its sigma_max is a lower bound; left out of the statistics and the "
                         "fit.")
    if report.off_mode:
        flagged = "; ".join(f"{s.label} *: {s.failure_mode}" for s in report.off_mode)
        footnotes.append(f"* failure mode not in report.fit_failure_modes "
                         f"({', '.join(report.options['fit_failure_modes'])}): {flagged}; the "
                         "disc did not split from the centre, so it did not measure the tensile "
                         "strength; left out of the statistics and the fit.")
    bearing = [s for s in report.specs if (s.metrics.get("bearing_zone_bonds") or 0) > 0]
    if bearing:
        flagged = "; ".join(f"{s.label}: {s.metrics['bearing_zone_bonds']} bonds within "
                            f"{s.metrics['bearing_zone_mm']:g} mm of the poles at "
                            f"{s.metrics['bearing_zone_factor']:g} x strength" for s in bearing)
        footnotes.append(f"Bearing zones (material.bearing_zone_mm) were on: {flagged}; the "
                         "peak is not the plain material's.")
    for capacity, law in CAPACITY_LAWS.items():
        runs = [s.label for s in report.specs
                if s.metrics.get("bond_capacity", "radius_squared") == capacity]
        if runs:
            which = "every specimen" if len(runs) == len(report.specs) else ", ".join(runs)
            footnotes.append(f"Bond strengths {law} (material.bond_capacity {capacity}), not "
                             f"the paper's T min(R)^2: {which}.")
    footnote = textwrap.fill(" ".join(footnotes), 110)
    # past FOOTNOTE_LINES lines the footnotes push the table's bottom up, not into the fit
    raised = FOOTNOTE_LINE * max(0, footnote.count("\n") + 1 - FOOTNOTE_LINES)
    display = statistics_display(tables["size_effect_statistics"])
    n = display.shape[1] - 1
    fig.text(0.1, 0.895 - below, "Size effect: the replicates of each diameter (sd with n - 1, "
             "se = sd / sqrt(n), 95 % CI of the mean: Student t)", fontsize=8.5, weight="bold")
    ax = fig.add_axes([0.08, 0.475 + raised, 0.88, 0.405 - below - raised])
    ax.axis("off")
    label_width = 0.3
    cells = ax.table(cellText=display.values.tolist(), colLabels=["", *display.columns[1:]],
                     cellLoc="center", bbox=[0.0, 0.0, 1.0, 1.0],
                     colWidths=[label_width] + [(1.0 - label_width) / n] * n)
    for (row, col), cell in cells.get_celld().items():
        if col == 0:
            cell.set_text_props(ha="left")
    cells.auto_set_font_size(False)
    cells.set_fontsize(6.5 if n <= 4 else 5.5)
    if footnotes:
        fig.text(0.1, 0.465 + raised, footnote, fontsize=8, va="top", color="C3")
    ax2 = fig.add_axes([0.06, 0.21, 0.9, 0.15])
    fig.text(0.1, 0.415, "Size-effect law sigma_N = B f_t / sqrt(1 + D/D0) + sigma_r",
             fontsize=10, weight="bold")
    if report.fit is None:
        ax2.axis("off")
        ax2.text(0, 0.8, textwrap.fill(report.fit_note, 100), fontsize=9, va="top")
    else:
        fig.text(0.1, 0.402, textwrap.fill(
            f"Weighted least squares over the fitted replicates ({report.fit.weighting}); "
            f"standard errors from the covariance (n/a: exactly determined, fixed or D0 = inf); "
            f"CI: {report.fit.boot_note}.", 125), fontsize=7, va="top")
        _table_on(ax2, tables["size_effect_fit"].drop(
            columns=["specimens", "weighting", "bootstrap", "model"]), fontsize=7)
        fig.text(0.1, 0.215, textwrap.fill(report.fit_note, 120), fontsize=8, va="top")
    notes = ("sigma_max = 2 P_max / (pi D L); v/D and CMOD at the peak; alpha: angle to the "
             "horizontal of the initial softening branch of sigma [MPa] against CMOD/D; FPZ width "
             "from the jump of the horizontal displacement at mid-height (bond band: the broken "
             "bonds' spread, a cross-check); energy shares as % of the external work W at the "
             "peak; n counts the replicates with a value; complete: the run passed its peak and "
             "ended by the stop criterion; failure mode: central split, pole crushing or mixed, "
             "from where the bonds broke (see Methods). Every replicate: the pages after this "
             "one. Tables: tables/*.csv; figures: figures/*.png.")
    fig.text(0.1, 0.06, textwrap.fill(notes, 105), fontsize=8, va="bottom")
    pdf.savefig(fig)
    plt.close(fig)


#: Specimens per page of the every-replicate table: a name such as D45_a060_s1 fits a column
#: of a page of eight.
REPLICATES_PER_PAGE = 8


def replicates_page(pdf, report, tables):
    """Every specimen's row of the size-effect table, one column each (an incomplete one
    flagged ``*``), :data:`REPLICATES_PER_PAGE` to a page."""
    table = tables["size_effect"].drop(columns=["D_mm", "stop_reason"])
    table["specimen"] = [s.label if s.complete else f"{s.label} *" for s in report.specs]
    pages = math.ceil(len(table) / REPLICATES_PER_PAGE)
    for page in range(pages):
        part = table.iloc[page * REPLICATES_PER_PAGE:(page + 1) * REPLICATES_PER_PAGE]
        fig = plt.figure(figsize=PAGE)
        title = "Size effect: every replicate" + (f" ({page + 1} of {pages})" if pages > 1
                                                   else "")
        fig.text(0.06, 0.965, title, fontsize=13, weight="bold", va="top")
        n = len(part)
        ax = fig.add_axes([0.3, 0.1, 0.66, 0.82])
        _table_on(ax, part, transpose=True, fontsize=7.5 if n <= 4 else 6,
                  col_width=[min(0.95 / n, 0.25)] * n)
        pdf.savefig(fig)
        plt.close(fig)


#: characters of a monospaced text page's line (7.2 pt on A4 from the left margin)
LINE_CHARS = 118


def frame_lines(frame: pd.DataFrame, width=LINE_CHARS) -> list[str]:
    """``frame`` as text lines no wider than ``width``: its columns in blocks that fit, each
    block led by the first column (the rows' key) and set off by a blank line; numbers to
    four significant digits, so that a time step of 1e-8 s does not print as 0.0."""
    def fmt(value):
        return f"{value:.4g}"

    key, rest = frame.columns[0], list(frame.columns[1:])
    key_width = len(frame[[key]].to_string(index=False).splitlines()[0])
    blocks, block, used = [], [], key_width
    for col in rest:
        col_width = len(frame[[col]].to_string(index=False, float_format=fmt).splitlines()[0])
        if block and used + 2 + col_width > width:
            blocks.append(block)
            block, used = [], key_width
        block.append(col)
        used += 2 + col_width
    blocks.append(block)
    lines = []
    for cols in blocks:
        if lines:
            lines.append("")
        lines.extend(frame[[key, *cols]].to_string(index=False, float_format=fmt).splitlines())
    return lines


def text_pages(pdf, title, lines, per_page=78):
    """``lines`` of monospaced text under ``title``, ``per_page`` lines a page."""
    for start in range(0, max(len(lines), 1), per_page):
        fig = plt.figure(figsize=PAGE)
        fig.text(0.06, 0.965, title + (" (continued)" if start else ""), fontsize=13,
                 weight="bold", va="top")
        fig.text(0.06, 0.935, "\n".join(lines[start:start + per_page]), fontsize=7.2,
                 family="monospace", va="top")
        pdf.savefig(fig)
        plt.close(fig)


def input_lines(inputs: pd.DataFrame, input_tables) -> list[str]:
    """The inputs page's text: the ``inputs`` table by section, then each of ``input_tables``."""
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
            lines.extend(textwrap.wrap(text, LINE_CHARS, subsequent_indent="      ") or [text])
    for path in input_tables:
        lines.append("")
        lines.append(f"Table {Path(path).name}")
        frame = pd.read_csv(path)
        lines.extend("  " + ln for ln in frame.head(25).to_string(index=False).splitlines())
    return lines


#: The Methods paragraph on the failure mode, with the constants of ctdem.analysis.failure.
FAILURE_METHOD = textwrap.fill(
    "Failure mode. A Brazilian test measures the tensile strength only when the disc splits "
    "along the loaded diameter from the centre. Positions are the bonds' midpoints (initial "
    "centres), R = D/2. Of the bonds broken up to the peak, the central share lies in the band "
    f"|x| < {failure.CENTRAL_BAND_HALF_WIDTH:g} R, |y| < {failure.CENTRAL_BAND_HALF_HEIGHT:g} R, "
    f"the loader share in the zones |y| > {failure.LOADER_ZONE_FROM:g} R, the contact zones "
    f"within {1 - failure.LOADER_ZONE_FROM:.1f} R of the poles (nearer the centre the split's "
    "own tension reaches along the loaded diameter: Hondros's elastic solution puts its sign "
    "change at 0.70 to 0.87 R for bearing widths D/4 to D/15). The final crack runs "
    f"from pole to pole when each of {failure.CRACK_BINS} equal bins of y over "
    f"|y| <= {failure.CRACK_HALF_SPAN:g} R holds a bond broken by the end within "
    f"|x| < {failure.CRACK_STRIP_HALF_WIDTH:g} R, and it opens there when the centre of the "
    "jump of ux across mid-height at the end (fitted as for the FPZ) lies in the same strip: "
    "broken bonds along the diameter do not make a split when the disc opens along another "
    "chord. central_split: a crack from pole to pole that opens in the strip (or whose opening "
    "is not located) and a "
    f"loader share below {failure.LOADER_AREA_SHARE:.3f} (the zones' share of the disc's area: "
    "no more damage there than a uniform spread would put); pole_crushing: a loader share of "
    f"at least {failure.POLE_CRUSHING_SHARE:g} and no crack from pole to pole; mixed: otherwise. "
    "A run whose mode is not in report.fit_failure_modes (default central_split) is marked in "
    "every table (failure_mode; * on the first page) and figure (\"(<mode>)\" in legends and "
    "titles) and left out of the size-effect fit.", 94)


METHODS = f"""\
Strength. sigma = 2 P / (pi D L), P the force on the top loading body, L the out-of-plane
length (analysis.thickness_mm, else the specimen's thickness_m, pack.thickness_mm: by
ctdem's convention one fixed length, 1 mm, the diameter of the paper's aggregate spheres,
whose "one row of aggregate and mortar particles" is its L). The solver's masses are those
of 3-D spheres and nothing in it depends on L, so under the paper's bond capacity every
stress and E scale as 1/L. A fixed L keeps sigma_max with P_max when the matrix resolution
changes, as the paper found from d_min 0.35 to 0.10 mm (ctdem: P_max +8 %); the mean sphere
diameter, ctdem's earlier L, moved sigma_max by 80 % there. At L = 1 mm a virtual compression
test of the CT series' assembly gives E = 0.35 E_c and its discs' rising branch 0.48 E_c
(BENCHMARKS.md, paper). The paper reports about 3 E_c, but an elastic disc that stiff would
peak at v/D <= 0.12 % under any loader 0.001 D wide or wider, not at its 0.36 %: its curves
imply 0.3-0.75 E_c at the L of its strength, if elastic to the peak. The peak is the sample
of largest P; v/D and CMOD are read there.

Brittleness angle alpha. Least-squares line through the post-peak samples of sigma [MPa]
against CMOD/D (per mille unless analysis.alpha_cmod_unit says percent) whose stress lies
between analysis.alpha_upper and analysis.alpha_lower times sigma_max (default 0.9 and 0.6),
up to the first sample below the lower bound; alpha = atan(-slope) in degrees: 0 = plateau,
90 = vertical drop (a chord from the peak when fewer than two samples fall in the window).
Snap-back: after the peak, v falls back by more than analysis.snap_back_tolerance of the
largest v while CMOD grows.

FPZ width. Particles in the mid-height strip |y| < fpz_strip_mm/2 (central 90 % of the chord);
ux fitted by least squares as a + b x + c y + (J + K y) ramp((x - xc)/w), the ramp rising
linearly over the width w (K: the halves turn apart); xc and w searched on a grid of
fpz_bin_mm, then ten times finer. Loose particles (residual above 6 robust sd and above J)
are left out and the fit repeated. A crack crossing the strip at an angle looks to a vertical
ramp as wide as its travel across the strip: the fit is repeated along the median line of the
bonds broken in the strip (ramp((x - s y - xc)/w), s from their least-absolute-deviation line)
and kept where it explains more (inclination_deg in metrics.json; w stays the width along x
at mid-height). w is the FPZ width when J > 0, w < D/3 and the ramp explains at least
fpz_threshold of the non-uniform variance.
Cross-check: the q..1-q spread of the broken bonds' midpoints in the strip / (1 - 2q).
Crack opening and sliding: the jumps J of ux and uy across the same zone at each state.

Energy. Terms of /series/energy (J): W = sum P dv; elastic normal and tangential; friction
(plastic dissipation D_p); kinetic; numerical damping D_n; removed bonds (tensile, shear);
residual = W - internal. Shares are fractions of W. Absorbed = internal energy of the band
|x| < band_width/2 (4 mm by default), released = that of the rest. Figures normalise by
0.25 pi D^2. Up to the first cracks the split is elastic and set by how narrowly the loaders
bear: in Michell's solution for loads over two chords b (ctdem.analysis.elastic_disc) the
4 mm band holds 1.45 (D = 50 mm) and 0.82 (150 mm) of the rest's energy at b = 2.5 mm, 0.40
and 0.11 at b = D/4.

Bonds and contacts. Bonds broken up to the step of the peak and after it, by kind (matrix:
matrix-matrix, ITZ: aggregate-matrix) and mode (tension, shear). Coordination number
2 contacts / particles. Strong forces: compressive (tensile) normal forces above
analysis.strong_force_fraction of the largest compressive (tensile) one, as the paper's
text defines them; the share above the mean force (its Fig. 12 caption) is given beside
them. Contacts with the loading bodies are left out.

Loading. specimen.loading (metrics' loading_kind): strips, the default, are bearing strips as
EN 12390-6 and ASTM C496 use them, a row of spheres of width specimen.strip_width_fraction D
(1/4) as stiff as the matrix, each sphere bedded onto the disc's surface by at most the strip's
thickness (4/150 D), so the load spreads over the strip's width from the first step; rod is the
paper's one stiff sphere (radius 5 D), plates a flat row of stiff spheres of width D/6, jaws the
ISRM curved jaws. The rod and D/6 plates crushed the sample's discs under the loaders; the
strips split them from the centre (BENCHMARKS.md, loading). sigma = 2 P / (pi D L) is the
point-load formula for every body: for a load spread over b = D/4 the centre's tension differs
from it by a factor of b/D only (Hondros' elastic solution), the same for every diameter.

Complete runs. A run is complete when it passed its peak and the solver ended it by a stop
criterion: bonds broke, the crack opened and P stayed below dem.stop_fraction P_max after the
peak (sim.h5's stop_reason "P below ... P_max after the peak"), or CMOD grew by
dem.stop_cmod_over_d D since the peak ("CMOD past ... per mille of D after the peak": the
crack is open through; the halves of a disc split under wide strips bear on them again and
would be squeezed on), once P has also fallen below 0.8 P_max after the peak (where the FPZ
is read) or climbed back to {STOP_CLIMB_BACK:g} P_max (the halves bear again, and their
load must not stand as the split's peak), else by {STOP_CMOD_CAP:g} times that. A run ended
by dem.max_steps,
dem.max_displacement_mm or dem.max_cmod_mm is incomplete even if P fell a little: its peak may
not have been reached, so its sigma_max is a lower bound. A sim.h5 without stop_reason is
complete when P fell below {SERIES_FALL_FRACTION:g} P_max after the peak (complete_from =
series). Incomplete runs are flagged in every table (complete = no; * on the first page) and
figure ("(incomplete: <reason>)" in legends and titles) and left out of the size-effect fit.

{FAILURE_METHOD}

Spares. With specimen.spares k > 0 (the workflow's), a replicate the fit leaves out
(incomplete, of another failure mode, or not quasi-static) is replaced by a spare, as a
laboratory tests another disc: loaded along the same axis at the same centre, cut from another
matrix packed around the same grains (the first pack seed above the configured ones not yet
tested there). A spare left out is replaced in turn until the diameter's k spares are spent.
Every test stays in the tables and figures, the replaced ones marked; the first page names
each spare and the test it stands in for.

Bond capacity. A bond breaks in tension at T min(R)^2 and its shear cohesion is C min(R)^2
(material.bond_capacity radius_squared, the paper's and YADE's law): a crack then crosses
bonds that carry T R^2 each, about T R / 2 per unit length, so the solid's strength in MPa
scales with R / L. radius_length (T min(R) L, C min(R) L) makes it T L / 2 whatever R;
radius_mean_squared (T Rm^2, C Rm^2, Rm the two spheres' mean radius) strengthens the bonds
between unequal spheres, a diagnosis of the paper's strengths. A run with either is named on
the first page and its metrics carry bond_capacity.

Bearing zones. material.bearing_zone_mm H (off by default) multiplies by
material.bearing_zone_factor the tensile strength and cohesion of the bonds with both spheres
within H of a pole (|y| > R - H), as the YADE cross-check does to keep the failure off the
loaders; a run with them is named on the first page and its metrics carry bearing_zone_*.

Size effect. Per diameter, over the replicates the fit uses (complete runs of an
accepted failure mode): n (the replicates with a value),
mean, sd (n - 1 in the denominator), se = sd / sqrt(n) and the 95 % CI of the mean, Student t
with n - 1 degrees of freedom; n = 1 gives the mean only. sigma_N = B f_t / sqrt(1 + D/D0)
+ sigma_r by weighted least squares over every replicate (weights 1/sd_D^2, sd_D the scatter
of its diameter; the pooled sd of all diameters where a diameter has one replicate or sd 0),
searched over 1/D0 >= 0 (1/D0 = 0: a constant strength, no size effect); the residual term
sigma_r (the large-size asymptote) from 4 diameters on (report.size_effect_model); no fit
below two diameters. 95 % CIs of the parameters and of the fall of the law from the smallest
to the largest D: percentile bootstrap, the replicates of each diameter resampled with
replacement and refitted (weights kept, fixed seed). The size effect is resolved when the
fall's CI excludes 0. With few replicates per diameter the percentile bootstrap interval is
narrower than a t interval (it uses no t quantile): read it as a lower bound of the spread.
"""


def reference_lines(table: pd.DataFrame) -> list[str]:
    """The reference page: each reference number against the valid replicates' mean and
    95 % interval, their ratio and whether they agree within 15 %."""
    lines = ["Each reference number (report.reference_csv) against the mean and Student t 95 % "
             "interval of the valid",
             "replicates (complete, of an accepted failure mode, quasi-static) at its diameter; "
             "a drop is 100 (1 - mean(D_to) / mean(D)),",
             "its interval a percentile bootstrap over the replicates of both. agrees: the mean "
             "within 15 % of the reference.", ""]
    if table.empty:
        return lines + ["No reference row is of a diameter of this report."]
    shown = table.assign(D=[f"{a:g}" if not np.isfinite(b) else f"{a:g}->{b:g}"
                            for a, b in zip(table["D_mm"], table["D_to_mm"])])
    shown = shown[["quantity", "unit", "D", "reference", "n", "mean", "ci_low", "ci_high",
                   "ratio", "agrees"]]
    return lines + shown.to_string(index=False, float_format=lambda v: f"{v:.4g}").splitlines()


def image_page(pdf, path, caption):
    """A page holding the image ``path`` (landscape when wide) and its caption."""
    image = mpimg.imread(path)
    wide = image.shape[1] > image.shape[0]
    fig = plt.figure(figsize=PAGE[::-1] if wide else PAGE)  # landscape for a wide image
    ax = fig.add_axes([0.04, 0.14, 0.92, 0.8] if wide else [0.06, 0.2, 0.88, 0.74])
    ax.imshow(image)
    ax.axis("off")
    ax.set_title(Path(path).name, fontsize=10)
    add_caption(fig, caption)
    pdf.savefig(fig)
    plt.close(fig)


def write_pdf(out_dir, report, tables, figures) -> tuple[Path, list[Path]]:
    """Write ``report.pdf`` under ``out_dir``, and each figure as ``figures/<name>.png``.

    Pages: the summary, the inputs, the methods, the speed and accuracy of the runs (and
    of the numerical knobs, with their Pareto figures, when given), the earlier stages'
    figures, then ``figures`` in order, each also written as PNG (by a second process where
    one is free, :class:`ctdem.report.pngs.PngWriter`); the PDF is in place only once every
    PNG is.

    Parameters
    ----------
    out_dir : Path
        The report's folder.
    report : ctdem.report.inputs.ReportData
    tables : dict of str to pandas.DataFrame
        The report's tables (:func:`ctdem.report.tables.report_tables`).
    figures : list of (str, Figure, str)
        Name, figure and caption (:func:`ctdem.report.figures.make_figures`).

    Returns
    -------
    (Path, list of Path)
        The PDF and the PNGs.
    """
    dpi = report.options["dpi"]
    pdf_path = out_dir / "report.pdf"
    title = f"Size effect in the Brazilian test: {report.sample.get('name', 'specimens')}"
    written_figures = [out_dir / "figures" / f"{name}.png" for name, _fig, _caption in figures]
    pngs = PngWriter(figures, written_figures, dpi)
    with atomic_path(pdf_path) as tmp_pdf:
        with PdfPages(tmp_pdf) as pdf:
            summary_page(pdf, report, tables, title)
            replicates_page(pdf, report, tables)
            if "reference" in tables:
                text_pages(pdf, "Against the reference (report.reference_csv)",
                           reference_lines(tables["reference"]))
            text_pages(pdf, "Inputs", input_lines(tables["inputs"], report.input_tables))
            text_pages(pdf, "Methods", METHODS.splitlines())
            text_pages(pdf, "Speed and accuracy of the runs", frame_lines(tables["numerics"]))
            if report.speed is not None:
                text_pages(pdf, "Speed and accuracy of the numerical knobs (benchmarks)",
                           frame_lines(report.speed))
                for path in report.speed_figures:
                    image_page(pdf, path, f"Speed against accuracy of the numerical knobs "
                               f"({pareto_metric(path)}): for each setting, |mean error| + "
                               "standard error over the seeds (each seed's error the mean over "
                               "its round-off replicates, or one run on the preset candidates' "
                               "extra seeds) against the mean wall time, CT and random discs; "
                               "dashed, the Pareto fronts (benchmarks/trade).")
            for path in report.extra_figures:
                caption = EXTRA_CAPTIONS.get(Path(path).stem, f"Figure of an earlier stage: "
                                             f"{Path(path).name}.")
                image_page(pdf, path, caption)
            for _name, fig, _caption in figures:
                pdf.savefig(fig, dpi=dpi)  # the resolution of the rasterized particle maps
            info = pdf.infodict()
            info["Title"] = title
            info["Subject"] = json.dumps([s.label for s in report.specs])
        pngs.finish()
    for _name, fig, _caption in figures:
        plt.close(fig)
    return pdf_path, written_figures
