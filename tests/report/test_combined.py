"""The size-effect table across samples: the samples of a series pooled, per point and D."""

import json
import math

import pandas as pd
import pytest

from ctdem.config import defaults
from ctdem.errors import InputError
from ctdem.report.combined import pooled_table, replicates_table, write_combined
from ctdem.report.statistics import summarize


def _metrics(folder, name, D, sigma, complete=True, mode="central_split"):
    path = folder / name / "metrics.json"
    path.parent.mkdir(parents=True)
    path.write_text(json.dumps({"specimen": name, "D_mm": D, "sigma_max_MPa": sigma,
                                "complete": complete, "stop_reason": "stop_fraction",
                                "failure_mode": mode, "alpha_deg": 60.0}))
    return path


def _entries(tmp_path):
    """Two slices of one scan (series scan) and one other sample, D30 and D45."""
    rows = [("z020", 20, "D30_a000_s0", 30, 2.0), ("z020", 20, "D30_a090_s0", 30, 2.4),
            ("z060", 60, "D30_a000_s0", 30, 2.2), ("z060", 60, "D45", 45, 1.9),
            ("z060", 60, "D30_a090_s0", 30, 9.9, False),  # incomplete: a lower bound
            ("other", None, "D30_a000_s0", 30, 3.0)]
    entries = []
    for sample, slice_, name, D, sigma, *complete in rows:
        path = _metrics(tmp_path / sample, name, D, sigma, *complete)
        entries.append({"metrics": path, "series": "other" if sample == "other" else "scan",
                        "sample": sample, "slice": slice_})
    return entries


def test_the_replicates_of_every_slice_of_a_series_are_pooled_per_diameter(tmp_path):
    replicates = replicates_table(_entries(tmp_path), ("central_split",))
    assert list(replicates.columns[:5]) == ["series", "sample", "slice", "fitted", "specimen"]
    assert replicates["fitted"].tolist() == [True, True, True, True, False, True]
    pooled = pooled_table(replicates).set_index(["series", "D_mm"])
    scan30 = pooled.loc[("scan", 30)]
    assert (scan30["samples"], scan30["slices"]) == ("z020 z060", "20 60")
    assert (scan30["replicates"], scan30["fitted"]) == (4, 3)
    expected = summarize([2.0, 2.4, 2.2])  # the incomplete run left out
    assert scan30["sigma_max_MPa_n"] == 3
    assert scan30["sigma_max_MPa_mean"] == pytest.approx(expected.mean)
    assert scan30["sigma_max_MPa_ci95_low"] == pytest.approx(expected.ci_low)
    assert scan30["sigma_max_MPa_ci95_high"] == pytest.approx(expected.ci_high)
    assert pooled.loc[("scan", 45), "sigma_max_MPa_mean"] == pytest.approx(1.9)
    assert math.isnan(pooled.loc[("scan", 45), "sigma_max_MPa_sd"])  # one replicate
    other = pooled.loc[("other", 30)]
    assert (other["samples"], other["slices"], other["fitted"]) == ("other", "", 1)


def test_the_sweep_points_are_groups_of_their_own(tmp_path):
    entries = []
    for preset, sigma in (("fast", 2.5), ("balanced", 2.1)):
        for k in range(2):
            path = _metrics(tmp_path / preset, f"D30_a{90 * k:03d}_s0", 30, sigma + 0.1 * k)
            entries.append({"metrics": path, "series": "s", "sample": "s", "slice": None,
                            "preset": preset})
    pooled = pooled_table(replicates_table(entries, ("central_split",)))
    assert pooled[["preset", "fitted"]].values.tolist() == [["balanced", 2], ["fast", 2]]
    assert pooled["sigma_max_MPa_mean"].tolist() == pytest.approx([2.15, 2.55])


def test_write_combined_writes_both_tables_and_nothing_on_a_bad_metrics_file(tmp_path):
    entries = _entries(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    tables = write_combined(entries, out / "size_effect.csv", out / "replicates.csv", defaults())
    written = pd.read_csv(out / "size_effect.csv")
    assert len(written) == len(tables["size_effect"]) == 3
    assert pd.read_csv(out / "replicates.csv")["slice"].tolist()[:3] == [20, 20, 60]
    entries[2]["metrics"].write_text("{not json")
    (out / "size_effect.csv").unlink()
    (out / "replicates.csv").unlink()
    with pytest.raises(InputError, match="not valid JSON"):
        write_combined(entries, out / "size_effect.csv", out / "replicates.csv", defaults())
    assert list(out.iterdir()) == []
