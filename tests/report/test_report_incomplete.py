"""An incomplete run (stopped before its stop criterion) is marked everywhere and not fitted."""

import logging

import matplotlib
import pandas as pd
import pypdfium2 as pdfium
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import ctdem.analysis  # noqa: E402
import ctdem.report  # noqa: E402
from ctdem.config import defaults  # noqa: E402
from ctdem.report.figures import make_figures  # noqa: E402
from ctdem.report.inputs import load_inputs  # noqa: E402
from simfactory import analysed_specimens  # noqa: E402

MARK = "D100 (incomplete: max_steps)"
ALL_SPECIMENS = ("fig05_sigma_vD", "fig09_broken_bonds", "fig11_coordination",
                 "fig13_crack_displacements", "fig14_P_CMOD", "fig15_size_effect")


def _specimens(root, runs):
    """``(D_mm, P_max, stop_reason or None)`` runs, analysed (None: the stop criterion)."""
    return analysed_specimens(root, [(D, P, {} if reason is None else {"stop_reason": reason})
                                     for D, P, reason in runs])


def _config():
    config = defaults()
    config["report"]["dpi"] = 40
    return config


@pytest.fixture(scope="module")
def three(tmp_path_factory):
    """D50 and D200 complete, D100 stopped by max_steps; the report written."""
    root = tmp_path_factory.mktemp("incomplete")
    metrics = _specimens(root, ((50.0, 400.0, None), (100.0, 650.0, "max_steps"),
                                (200.0, 1000.0, None)))
    result = ctdem.report.run(metrics, root / "out", _config())
    return root / "out", result, metrics


def test_the_fit_leaves_the_incomplete_specimen_out(three):
    out, result, _ = three
    assert result["fit"].points == 2
    fit = pd.read_csv(out / "tables" / "size_effect_fit.csv")
    assert set(fit["specimens"]) == {"D50 D200"} and set(fit["points"]) == {2}


def test_every_specimen_table_marks_it(three):
    out, _, _ = three
    table = pd.read_csv(out / "tables" / "size_effect.csv")
    assert list(table["specimen"]) == ["D50", "D100", "D200"]
    assert list(table["complete"]) == [True, False, True]
    assert table["stop_reason"][1] == "max_steps"
    assert table["stop_reason"][0].startswith("P below")
    for name in ("energy", "contacts", "numerics"):
        assert list(pd.read_csv(out / "tables" / f"{name}.csv")["complete"]) == [True, False,
                                                                                   True]


def _labels(fig):
    """Every legend entry and title of a figure."""
    texts = [fig._suptitle.get_text()] if fig._suptitle is not None else []
    for ax in fig.axes:
        texts.append(ax.get_title())
        legend = ax.get_legend()
        if legend is not None:
            texts.extend(t.get_text() for t in legend.get_texts())
    return texts


def test_every_figure_that_shows_it_marks_it(three):
    _, _, metrics = three
    report = load_inputs(metrics, _config())
    figures = make_figures(report)
    try:
        labels = {name: _labels(fig) for name, fig, _ in figures}
        for name in ALL_SPECIMENS:
            assert any(MARK in text for text in labels[name]), name
        assert "DEM, left out of the fit: " + MARK in labels["fig15_size_effect"]
        ours = [name for name in labels if name.endswith("_D100")]
        assert len(ours) == 5
        for name in ours:
            assert any(MARK in text for text in labels[name]), name
        for name in labels:
            if name.endswith(("_D50", "_D200")):
                assert not any("incomplete" in text for text in labels[name]), name
    finally:
        for _, fig, _ in figures:
            plt.close(fig)


def test_the_summary_page_names_it_and_the_methods_say_what_complete_means(three):
    out, _, _ = three
    pdf = pdfium.PdfDocument(out / "report.pdf")
    first = pdf[0].get_textpage().get_text_range()
    assert "D100 *" in first and "max_steps" in first
    assert "1 of 3 specimens left out" in " ".join(first.split())
    methods = " ".join(" ".join(pdf[k].get_textpage().get_text_range().split())
                       for k in range(1, len(pdf)))
    assert "A run is complete when it passed its peak" in methods


def test_below_two_complete_diameters_no_fit_and_the_report_says_why(tmp_path, caplog):
    metrics = _specimens(tmp_path, ((50.0, 400.0, None), (100.0, 650.0, "CMOD limit")))
    with caplog.at_level(logging.WARNING, logger="ctdem"):
        result = ctdem.report.run(metrics, tmp_path / "out", _config())
    assert result["fit"] is None
    assert pd.read_csv(tmp_path / "out" / "tables" / "size_effect_fit.csv").empty
    first = " ".join(pdfium.PdfDocument(tmp_path / "out" / "report.pdf")[0].get_textpage()
                     .get_text_range().split())
    assert "No size-effect fit: 1 diameter among the complete specimens" in first
    assert "D100 (CMOD limit)" in first
    assert any("left out as incomplete" in r.getMessage() for r in caplog.records)
