"""A report of replicates (several specimens per diameter, one of them alone): the size-effect
table holds the per-diameter statistics, the first page the sentence."""

import json
import math
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
import pypdfium2 as pdfium
import pytest
from scipy import stats

matplotlib.use("Agg")

import ctdem.analysis  # noqa: E402
import ctdem.report  # noqa: E402
from ctdem.config import defaults  # noqa: E402
from ctdem.report.sizeeffect import bazant  # noqa: E402
from simfactory import make_sim  # noqa: E402

#: (D [mm], replicate) of the specimens: three at 50 and 100 mm, one at 200 mm.
SPECIMENS = [(50.0, 1), (50.0, 2), (50.0, 3), (100.0, 1), (100.0, 2), (100.0, 3), (200.0, 1)]
#: Relative scatter of P_max between replicates (+-2 %, ordered so each diameter has spread).
SCATTER = {1: -0.02, 2: 0.0, 3: 0.02}


@pytest.fixture(scope="module")
def replicates(tmp_path_factory):
    root = tmp_path_factory.mktemp("replicates")
    metrics = []
    for D, k in SPECIMENS:
        folder = root / f"D{D:g}_a{60 * k:03d}_s{k}"
        folder.mkdir()
        sigma = bazant(D, 5.0, 100.0) * (1 + SCATTER[k])  # MPa; L = 1 mm
        make_sim(folder / "sim.h5", D_mm=D, P_max=sigma * math.pi * D / 2, seed=k)
        ctdem.analysis.run(folder / "sim.h5", folder / "metrics.json", defaults())
        metrics.append(folder / "metrics.json")
    config = defaults()
    config["report"]["dpi"] = 40
    result = ctdem.report.run(metrics, root / "out", config)
    return root / "out", result, metrics


def test_the_size_effect_table_holds_the_statistics_of_each_diameter(replicates):
    out, _, metrics = replicates
    values = {}
    for path in metrics:
        m = json.loads(Path(path).read_text())
        values.setdefault(m["D_mm"], []).append(m["sigma_max_MPa"])
    table = pd.read_csv(out / "tables" / "size_effect_statistics.csv")
    assert list(table.columns) == ["quantity", "statistic", "D50_mm", "D100_mm", "D200_mm"]
    assert list(table.iloc[0, 2:]) == [3, 3, 1]
    sig = table[table["quantity"] == "sigma_max_MPa"].set_index("statistic")
    for D in (50.0, 100.0):
        x = np.array(values[D])
        col = sig[f"D{D:g}_mm"]
        se = x.std(ddof=1) / math.sqrt(3)
        assert col["n"] == 3 and col["mean"] == pytest.approx(x.mean(), rel=1e-9)
        assert col["sd"] == pytest.approx(x.std(ddof=1), rel=1e-9)
        assert col["se"] == pytest.approx(se, rel=1e-9)
        low, high = stats.t.interval(0.95, 2, loc=x.mean(), scale=se)
        assert (col["ci95_low"], col["ci95_high"]) == pytest.approx((low, high), rel=1e-9)
    alone = sig["D200_mm"]
    assert alone["n"] == 1 and alone["mean"] == pytest.approx(values[200.0][0], rel=1e-9)
    assert all(math.isnan(alone[k]) for k in ("sd", "se", "ci95_low", "ci95_high"))
    assert set(table["quantity"]) >= {"alpha_deg", "fpz_width_mm", "v_over_D_peak_percent",
                                      "elastic_share_peak_percent", "damping_share_peak_percent"}
    every = pd.read_csv(out / "tables" / "size_effect.csv")
    assert len(every) == 7  # every replicate still has its row


def test_the_fit_uses_every_replicate_and_the_first_page_says_the_fall(replicates):
    out, result, _ = replicates
    fit = result["fit"]
    assert fit.points == 7 and fit.boot is not None
    assert "the pooled sd" in fit.weighting and "D = 200 mm" in fit.weighting
    low, high = fit.intervals()["fall"]
    assert 0 < low < fit.fall < high
    table = pd.read_csv(out / "tables" / "size_effect_fit.csv").set_index("parameter")
    assert table.loc["fall D 50-200 mm", "value"] == pytest.approx(fit.fall)
    pdf = pdfium.PdfDocument(out / "report.pdf")
    first = " ".join(pdf[0].get_textpage().get_text_range().split())
    assert (f"sigma_max falls by {fit.fall:.1f} % (95 % CI {low:.1f} to {high:.1f} %) "
            "from D = 50 to D = 200 mm.") in first
    assert "n = 1: no scatter" in first and "sigma_max [MPa]" in first
    second = " ".join(pdf[1].get_textpage().get_text_range().split())
    assert "every replicate" in second and "D50_3" in second
