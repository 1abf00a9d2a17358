"""Random 3-phase mesostructure at the paper's scale (paper Sect. 8): counts, grading, contacts."""

import numpy as np
import pytest

from ctdem.config import load_config
from ctdem.pack.grading import parse_grading
from ctdem.pack.quality import packing_report
from ctdem.pack.random import pack_random


@pytest.mark.slow
def test_d74_has_the_papers_sphere_count_grading_and_coordination():
    cfg = load_config("config/paper.yaml")
    asm = pack_random(74e-3, cfg["pack"])
    grading = parse_grading(cfg["pack"]["random"]["grading"], "paper.yaml", "g")
    rep = packing_report(asm, grading, None, np.pi * 37e-3**2)
    assert asm.n == pytest.approx(10_000, rel=0.15)
    assert rep["grading_error_max"] <= 0.05
    assert 4.6 <= rep["coordination"] <= 5.0
    assert rep["overlap_max"] <= 0.05
    assert np.all(np.hypot(asm.x, asm.y) + asm.r <= 37e-3 * (1 + 1e-9))
    assert rep["filled_fraction"] > 0.8
    agg = asm.phase == 2
    assert np.all(2 * asm.r[agg] >= 2e-3) and np.all(2 * asm.r[~agg] < 2e-3)
    again = pack_random(74e-3, cfg["pack"])
    assert np.array_equal(again.x, asm.x)


def test_a_small_disc_has_no_holes_where_the_largest_class_did_not_fit():
    # D = 40 mm with 2-8 mm aggregates: the largest class cannot reach its share, and before
    # the hole stage of front_pack whole regions next to the wall stayed empty (0.67 filled)
    cfg = load_config("config/config.yaml")
    cfg["pack"]["random"]["grading"] = [{"d_min_mm": 0.4, "d_max_mm": 1.6, "percent": 55.0},
                                        {"d_min_mm": 2.0, "d_max_mm": 8.0, "percent": 45.0}]
    asm = pack_random(40e-3, cfg["pack"], seed=2)
    rep = packing_report(asm, None, None, np.pi * 20e-3**2)
    assert rep["filled_fraction"] > 0.8
    assert rep["overlap_max"] <= 0.05
