"""Reference numbers against replicates: the table's statistics on constructed replicate sets,
and the reference CSV's checks."""

import math
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from ctdem.errors import InputError
from ctdem.formats.reference import read_reference
from ctdem.report.reference import DROP, QUANTITIES, reference_table


def _run(D_mm, sigma, fitted=True, **metrics):
    return SimpleNamespace(D_mm=D_mm, fitted=fitted,
                           metrics={"sigma_max_MPa": sigma, **metrics})


def _reference(*rows):
    return pd.DataFrame([dict(zip(("quantity", "D_mm", "D_to_mm", "value", "source"), r))
                         for r in rows])


def test_a_quantity_is_the_t_interval_of_its_valid_replicates_against_the_reference():
    runs = [_run(50.0, v) for v in (3.0, 3.2, 3.4, 3.6)] + [_run(50.0, 9.9, fitted=False)]
    row = reference_table(runs, _reference(("sigma_max_MPa", 50.0, math.nan, 3.5, "p"))).iloc[0]
    half = stats.t.ppf(0.975, 3) * np.std([3.0, 3.2, 3.4, 3.6], ddof=1) / 2.0
    assert row["n"] == 4 and row["mean"] == pytest.approx(3.3)  # the invalid run left out
    assert (row["ci_low"], row["ci_high"]) == pytest.approx((3.3 - half, 3.3 + half))
    assert row["ratio"] == pytest.approx(3.3 / 3.5) and row["agrees"]


def test_a_mean_more_than_15_percent_off_does_not_agree_and_missing_diameters_are_left_out():
    runs = [_run(50.0, v, coordination_start=c) for v, c in ((1.8, 4.9), (2.0, 4.7))]
    table = reference_table(runs, _reference(("sigma_max_MPa", 50.0, math.nan, 3.5, "p"),
                                             ("coordination_start", 50.0, math.nan, 4.9, "p"),
                                             ("sigma_max_MPa", 150.0, math.nan, 3.0, "p")))
    assert table["quantity"].tolist() == ["sigma_max_MPa", "coordination_start"]
    assert table["agrees"].tolist() == [False, True]
    assert table["ratio"].iloc[0] == pytest.approx(1.9 / 3.5)


def test_broken_bonds_per_1000_particles_compare_discs_of_other_sphere_counts():
    # 175 of 2500 (the paper's D50) and 350 of 5000: the same share, 70 per 1000
    runs = [_run(50.0, 2.0, broken_bonds_peak=b, particles=n) for b, n in ((175, 2500),
                                                                           (350, 5000))]
    row = reference_table(runs, _reference(("broken_bonds_peak_per_1000_particles", 50.0,
                                            math.nan, 70.0, "p"))).iloc[0]
    assert row["mean"] == pytest.approx(70.0) and row["ci_low"] == pytest.approx(70.0)
    assert row["agrees"]


def test_a_drop_is_of_the_means_with_a_bootstrap_interval_that_holds_it():
    """Replicates at 74 mm of mean 2.5 MPa and at 100 mm of mean 2.1 MPa: a 16 % drop; the
    percentile bootstrap interval holds it, and shrinks tenfold with a tenth of the scatter."""
    offsets = np.array([-0.1, 0.1, -0.05, 0.05, 0.0, 0.0])

    def runs(scale):
        return [_run(D, mean + scale * d) for D, mean in ((74.0, 2.5), (100.0, 2.1))
                for d in offsets]

    ref = _reference((DROP, 74.0, 100.0, 16.0, "paper"))
    wide, narrow = (reference_table(runs(scale), ref).iloc[0] for scale in (1.0, 0.1))
    assert wide["mean"] == pytest.approx(16.0) and narrow["mean"] == pytest.approx(16.0)
    assert wide["ci_low"] < 16.0 < wide["ci_high"] and wide["agrees"] and wide["n"] == 6
    assert narrow["ci_high"] - narrow["ci_low"] == pytest.approx(
        (wide["ci_high"] - wide["ci_low"]) / 10, rel=0.25)


def test_the_paper_digest_reads_and_names_only_known_quantities():
    table = read_reference("config/paper/digest.csv", QUANTITIES, DROP)
    assert set(table["quantity"]) <= set(QUANTITIES) | {DROP}
    drops = table[table["quantity"] == DROP]
    assert drops[["D_mm", "D_to_mm", "value"]].values.tolist() == \
        [[74.0, 100.0, 16.0], [100.0, 150.0, 3.0], [150.0, 290.0, 2.5]]


@pytest.mark.parametrize("text, field, words", [
    ("quantity,D_mm,value,source\nsigma_max_MPa,50,3.5,p\n", "D_to_mm", "column missing"),
    ("quantity,D_mm,D_to_mm,value,source\nstrength,50,,3.5,p\n", "quantity (row 2)",
     "'strength' is unknown"),
    ("quantity,D_mm,D_to_mm,value,source\nsigma_max_MPa,-5,,3.5,p\n", "D_mm (row 2)",
     "not a positive number"),
    (f"quantity,D_mm,D_to_mm,value,source\n{DROP},74,,16,p\n", "D_to_mm (row 2)",
     "not a positive number"),
])
def test_a_bad_reference_csv_is_refused_naming_the_file_the_row_and_the_column(tmp_path, text,
                                                                               field, words):
    path = tmp_path / "ref.csv"
    path.write_text(text)
    with pytest.raises(InputError) as caught:
        read_reference(path, QUANTITIES, DROP)
    assert caught.value.path == str(path) and caught.value.field == field
    assert words in caught.value.problem


def test_the_inputs_of_a_random_mesostructure_leave_out_the_segmentation():
    from ctdem.config import defaults
    from ctdem.report.tables import inputs_table

    random = inputs_table({"name": "random", "image": "random", "random": True}, defaults(), [])
    slice_ = inputs_table({"name": "mortar", "image": "a.pgm", "random": False}, defaults(), [])
    assert "segment" not in set(random["section"]) and "pack" in set(random["section"])
    assert "segment" in set(slice_["section"])
