"""`ctdem report` end to end: the PDF is rendered to PNG and checked page by page."""

import json

import matplotlib
import numpy as np
import pandas as pd
import pypdfium2 as pdfium
import pytest

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import ctdem.analysis  # noqa: E402
import ctdem.report  # noqa: E402
from ctdem.cli import main  # noqa: E402
from ctdem.config import defaults  # noqa: E402
from ctdem.errors import InputError  # noqa: E402
from simfactory import make_sim  # noqa: E402

PER_SPECIMEN = ("fig07_energy", "fig08_energy_band", "fig10_broken_map", "fig12_forces",
                "fig16_deformed")
ALL_SPECIMENS = ("fig05_sigma_vD", "fig09_broken_bonds", "fig11_coordination",
                 "fig13_crack_displacements", "fig14_P_CMOD", "fig15_size_effect")


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    root = tmp_path_factory.mktemp("report")
    metrics = []
    for D, P, snap in ((50.0, 400.0, False), (100.0, 650.0, True)):
        folder = root / f"D{D:g}"
        folder.mkdir()
        make_sim(folder / "sim.h5", D_mm=D, P_max=P, snap_back=snap)
        ctdem.analysis.run(folder / "sim.h5", folder / "metrics.json", defaults())
        metrics.append(folder / "metrics.json")
    fig, ax = plt.subplots(figsize=(3, 2))
    ax.imshow(np.random.default_rng(0).uniform(size=(20, 30)))
    fig.savefig(root / "overlay.png")
    plt.close(fig)
    pd.DataFrame({"phase": ["void", "matrix", "aggregate"], "fraction": [0.02, 0.5, 0.48]}) \
        .to_csv(root / "phase_fractions.csv", index=False)
    pd.DataFrame({"D_mm": [50, 100], "sigma_MPa": [5.3, 4.0]}).to_csv(root / "exp.csv", index=False)
    return root, metrics


@pytest.fixture(scope="module")
def report(inputs):
    root, metrics = inputs
    config = defaults()
    config["report"]["experiments_csv"] = str(root / "exp.csv")
    config["report"]["dpi"] = 60
    pd.DataFrame({"knob": ["dt_safety", "dt_safety"], "value": [0.5, 0.8],
                  "sigma_max_MPa": [3.51, 3.50], "wall_s": [200.0, 125.0]}) \
        .to_csv(root / "knobs.csv", index=False)
    config["report"]["speed_accuracy_csv"] = str(root / "knobs.csv")
    (root / "figures").mkdir()
    fig, ax = plt.subplots()
    ax.loglog([1, 10], [5, 1], "o--")
    fig.savefig(root / "figures" / "pareto_sigma_max.png")  # as benchmarks/trade writes it
    plt.close(fig)
    out = root / "results"
    result = ctdem.report.run(metrics, out, config, extra_figures=[root / "overlay.png"],
                         input_tables=[root / "phase_fractions.csv"])
    return out, result, metrics


def test_every_figure_for_every_diameter_is_written(report):
    out, result, _ = report
    names = {p.stem for p in (out / "figures").glob("*.png")}
    expected = set(ALL_SPECIMENS) | {f"{f}_{d}" for f in PER_SPECIMEN for d in ("D50", "D100")}
    assert names == expected
    for path in result["figures"]:
        image = plt.imread(path)
        assert image.shape[0] > 100 and image[..., :3].std() > 0.05  # not blank


def test_tables_hold_the_metrics_and_the_fit(report):
    out, _, metrics = report
    table = pd.read_csv(out / "tables" / "size_effect.csv")
    assert list(table["D_mm"]) == [50.0, 100.0]
    for row, path in zip(table.itertuples(), metrics):
        m = json.loads(path.read_text())
        assert row.sigma_max_MPa == pytest.approx(m["sigma_max_MPa"])
        assert row.alpha_deg == pytest.approx(m["alpha_deg"])
        assert row.fpz_width_mm == pytest.approx(m["fpz_width_mm"])
    fit = pd.read_csv(out / "tables" / "size_effect_fit.csv")
    assert list(fit["parameter"]) == ["B f_t", "D0", "sigma_r", "fall D 50-100 mm"]
    s = table["sigma_max_MPa"].to_numpy()
    b, d0 = fit["value"][0], fit["value"][1]
    assert b / np.sqrt(1 + 50.0 / d0) == pytest.approx(s[0], rel=1e-6)  # 2 points: exact
    curves = pd.read_csv(out / "tables" / "curves_D100.csv")
    assert curves["sigma_MPa"].max() == pytest.approx(s[1])
    assert list(pd.read_csv(out / "tables" / "speed_accuracy.csv")["wall_s"]) == [200.0, 125.0]
    for name in ("energy", "contacts", "numerics", "inputs"):
        assert len(pd.read_csv(out / "tables" / f"{name}.csv")) >= 2


def _page_text(page):
    text = page.get_textpage()
    return text.get_text_range()


def test_pdf_pages_render_with_tables_labels_and_captions(report):
    out, result, _ = report
    pdf = pdfium.PdfDocument(out / "report.pdf")
    n_figures = len(result["figures"])
    n_images = 2  # the knobs' Pareto figure and the extra figure (overlay), before the figures
    front = len(pdf) - n_figures - n_images  # text pages before them
    assert front >= 4
    first = _page_text(pdf[0])
    assert "Size-effect law" in first and "D50" in first and "D100" in first
    assert "sigma_max [MPa]" in first
    inputs = " ".join(_page_text(pdf[k]) for k in range(1, front))
    for word in ("pixel_size_mm", "Packing", "Material", "Numerics", "Versions", "numba",
                 "aggregate", "FPZ width", "numerical knobs", "dt_safety"):
        assert word in inputs
    for k in range(front, len(pdf)):
        page = pdf[k]
        bitmap = page.render(scale=0.4).to_numpy()
        ink = (bitmap[..., :3] < 200).any(axis=-1).mean()
        assert ink > 0.01, f"page {k} looks blank"
        text = _page_text(page)
        assert len(text) > 120, f"page {k} has no caption"
    assert "Speed against accuracy of the numerical knobs (sigma_max)" in _page_text(pdf[front])
    for k in range(front + n_images, len(pdf)):
        text = _page_text(pdf[k])
        assert "[" in text and "]" in text, f"page {k}: no axis unit"
    size_page = next(_page_text(pdf[k]) for k in range(front, len(pdf))
                     if "Fig. 15" in _page_text(pdf[k]))
    assert "experiment" in size_page and "D [mm]" in size_page


def test_cli_report_and_bad_input_writes_nothing(inputs, tmp_path, capsys):
    root, metrics = inputs
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"D_mm": 50.0}))
    out = tmp_path / "results"
    assert main(["report", str(metrics[0]), str(bad), "-o", str(out)]) == 2
    assert "sigma_max_MPa" in capsys.readouterr().err
    assert not out.exists()
    config = defaults()
    pd.DataFrame({"D": [50]}).to_csv(tmp_path / "exp.csv", index=False)
    config["report"]["experiments_csv"] = str(tmp_path / "exp.csv")
    with pytest.raises(InputError, match="D_mm"):
        ctdem.report.run(metrics, out, config)
    assert not out.exists()


def test_one_diameter_without_its_simulation_still_reports(inputs, tmp_path):
    _, metrics = inputs
    lone = tmp_path / "metrics.json"
    lone.write_text(metrics[0].read_text().replace('"sim_file": "sim.h5"', '"sim_file": "gone.h5"'))
    config = defaults()
    config["report"]["dpi"] = 40
    result = ctdem.report.run([lone], tmp_path / "out", config)
    names = {p.stem for p in result["figures"]}
    assert {"fig05_sigma_vD", "fig14_P_CMOD", "fig15_size_effect"} <= names
    assert not any(n.startswith("fig10") for n in names)  # maps need the simulation
    assert result["fit"] is None
    fit = pd.read_csv(tmp_path / "out" / "tables" / "size_effect_fit.csv")
    assert fit.empty
    pages = len(pdfium.PdfDocument(tmp_path / "out" / "report.pdf"))
    # text pages: summary, replicates, inputs (1-3), methods (1-2), numerics (0-1)
    assert 4 + len(names) <= pages <= 8 + len(names)


def test_report_cli_arguments_reach_run(monkeypatch, tmp_path):
    seen = {}
    monkeypatch.setattr(ctdem.report, "run",
                        lambda metrics, out, config, **kw: seen.update(metrics=metrics, out=out,
                                                                       config=config, **kw))
    code = main(["report", "a.json", "b.json", "--sims", "a.h5", "b.h5", "--figure", "o.png",
                 "--table", "p.csv", "-o", str(tmp_path)])
    assert code == 0
    assert seen["metrics"] == ["a.json", "b.json"] and seen["sims"] == ["a.h5", "b.h5"]
    assert seen["extra_figures"] == ["o.png"] and seen["input_tables"] == ["p.csv"]
    assert seen["config"]["report"]["size_effect_model"] == "auto"
