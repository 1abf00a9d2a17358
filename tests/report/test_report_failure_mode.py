"""A specimen that did not split from the centre is marked everywhere and left out of the fit."""

import matplotlib
import pandas as pd
import pypdfium2 as pdfium
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import ctdem.analysis  # noqa: E402
import ctdem.report  # noqa: E402
from ctdem.analysis.failure import MODES, UNCLASSIFIED  # noqa: E402
from ctdem.config import defaults  # noqa: E402
from ctdem.formats.sim import load_sim  # noqa: E402
from ctdem.report.figures import make_figures  # noqa: E402
from ctdem.report.inputs import Specimen, _left_out_text, load_inputs  # noqa: E402
from simfactory import analysed_specimens, loader_clusters, make_sim  # noqa: E402

MARK = "D100 (pole_crushing)"
ALL_SPECIMENS = ("fig05_sigma_vD", "fig09_broken_bonds", "fig11_coordination",
                 "fig13_crack_displacements", "fig14_P_CMOD", "fig15_size_effect")


def _config(modes=None):
    config = defaults()
    config["report"]["dpi"] = 40
    if modes is not None:
        config["report"]["fit_failure_modes"] = modes
    return config


@pytest.fixture(scope="module")
def three(tmp_path_factory):
    """D50 and D200 split in the centre (make_sim's crack band), D100 crushes under its
    loaders; all three complete; the report written with the default fit modes."""
    root = tmp_path_factory.mktemp("failure_mode")
    metrics = analysed_specimens(root, ((50.0, 400.0, {"breaks": None}),
                                        (100.0, 650.0, {"breaks": loader_clusters}),
                                        (200.0, 1000.0, {"breaks": None})))
    result = ctdem.report.run(metrics, root / "out", _config())
    return root / "out", result, metrics


def test_the_fit_leaves_the_pole_crushing_specimen_out(three):
    out, result, _ = three
    assert result["fit"].points == 2
    fit = pd.read_csv(out / "tables" / "size_effect_fit.csv")
    assert set(fit["specimens"]) == {"D50 D200"} and set(fit["points"]) == {2}


def test_with_the_mode_accepted_the_fit_takes_it_and_marks_nothing(three):
    _, _, metrics = three
    report = load_inputs(metrics, _config(["central_split", "pole_crushing"]))
    assert report.fit.points == 3 and not report.left_out
    assert [s.name for s in report.specs] == ["D50", "D100", "D200"]


def test_every_specimen_table_has_the_mode(three):
    out, _, _ = three
    modes = ["central_split", "pole_crushing", "central_split"]
    for name in ("size_effect", "energy", "contacts", "numerics"):
        table = pd.read_csv(out / "tables" / f"{name}.csv")
        assert list(table["failure_mode"]) == modes, name
        assert list(table["complete"]) == [True, True, True], name
    contacts = pd.read_csv(out / "tables" / "contacts.csv")
    assert list(contacts["loader_share_peak_percent"])[1] == 100.0
    assert list(contacts["crack_pole_to_pole"]) == [True, False, True]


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
    figures = make_figures(load_inputs(metrics, _config()))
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
                assert not any(f"({mode})" in text for mode in (*MODES, UNCLASSIFIED)
                               for text in labels[name]), name
    finally:
        for _, fig, _ in figures:
            plt.close(fig)


def test_the_summary_says_how_many_and_why_and_the_methods_state_the_rule(three):
    out, _, _ = three
    pdf = pdfium.PdfDocument(out / "report.pdf")
    first = " ".join(pdf[0].get_textpage().get_text_range().split())
    assert "D100 *" in first and "D50 *" not in first
    assert "1 of 3 specimens left out for their failure mode" in first
    assert "D100 (pole_crushing)" in first
    assert "Size-effect fit over 2 complete specimens of failure mode central_split" in first
    methods = " ".join(" ".join(pdf[k].get_textpage().get_text_range().split())
                       for k in range(1, len(pdf)))
    assert "Failure mode. A Brazilian test measures the tensile strength only" in methods
    assert "loader share below 0.104" in methods
    assert "within 0.2 R of the poles" in methods


def test_incomplete_and_off_mode_marks_combine_and_old_files_are_classified(tmp_path):
    both = Specimen("D100", {"D_mm": 100.0, "complete": False, "stop_reason": "max_steps",
                             "failure_mode": "mixed"})
    assert both.mark == "(incomplete: max_steps) (mixed)" and not both.fitted
    make_sim(tmp_path / "sim.h5", D_mm=50.0, breaks=loader_clusters)
    metrics = ctdem.analysis.run(tmp_path / "sim.h5", tmp_path / "metrics.json", defaults())
    old = {k: v for k, v in metrics.items() if k not in ("failure_mode", "failure")}
    assert Specimen("D50", old, load_sim(tmp_path / "sim.h5")).failure_mode == "pole_crushing"
    assert Specimen("D50", old).failure_mode == UNCLASSIFIED


def test_a_run_that_is_not_quasi_static_is_marked_and_left_out_of_the_fit():
    dynamic = Specimen("D100", {"D_mm": 100.0, "complete": True, "failure_mode": "central_split",
                                "quasi_static": False, "kinetic_share_loading": 0.072})
    steady = Specimen("D50", {"D_mm": 50.0, "complete": True, "failure_mode": "central_split",
                              "quasi_static": True})
    older = Specimen("D75", {"D_mm": 75.0, "complete": True, "failure_mode": "central_split"})
    assert not dynamic.fitted and dynamic.mark == "(not quasi-static)"
    assert steady.fitted and older.fitted  # a file without the verdict is not refused
    assert "left out as not quasi-static" in _left_out_text([steady, dynamic])
    assert "D100 (kinetic energy 7.2 % of W)" in _left_out_text([steady, dynamic])
