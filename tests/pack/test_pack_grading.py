"""Grading curves: parsing, the radii drawn, the shares measured."""

import numpy as np
import pytest

from ctdem.errors import InputError
from ctdem.pack.grading import achieved_shares, class_of, parse_grading

PAPER = [{"d_min_mm": 0.35, "d_max_mm": 0.5, "percent": 9.1},
         {"d_min_mm": 0.5, "d_max_mm": 1.0, "percent": 30.3},
         {"d_min_mm": 1.0, "d_max_mm": 2.0, "percent": 60.6}]


def test_parse_converts_to_si_and_shares():
    g = parse_grading(PAPER, "c.yaml", "pack.matrix_grading")
    assert g.d_min[0] == pytest.approx(0.35e-3)
    assert g.d_max[-1] == pytest.approx(2e-3)
    assert g.share.sum() == pytest.approx(1.0)
    assert g.share[2] == pytest.approx(0.606)


@pytest.mark.parametrize("classes, problem", [
    ([{"d_min_mm": 0.35, "d_max_mm": 1.0, "percent": 50},
      {"d_min_mm": 1.0, "d_max_mm": 2.0, "percent": 40}], "sum to 90"),
    ([{"d_min_mm": 1.0, "d_max_mm": 0.5, "percent": 100}], "d_min_mm >= d_max_mm"),
    ([{"d_min_mm": 0.3, "d_max_mm": 1.0, "percent": 50},
      {"d_min_mm": 0.8, "d_max_mm": 2.0, "percent": 50}], "overlap"),
    ([], "no size classes"),
])
def test_bad_gradings_name_the_field(classes, problem):
    with pytest.raises(InputError) as err:
        parse_grading(classes, "c.yaml", "pack.matrix_grading")
    assert problem in str(err.value)
    assert "c.yaml: pack.matrix_grading" in str(err.value)


def test_drawn_radii_follow_the_linear_sieve_curve():
    g = parse_grading(PAPER, "c", "g")
    streams = g.draw(1e-2, np.random.default_rng(0), margin=1.0)
    for c, radii in enumerate(streams):
        d = 2 * radii
        assert d.min() >= g.d_min[c] and d.max() <= g.d_max[c]
        # number density ~ d^-2: the mean area of a class is pi/4 d_min d_max
        assert np.mean(np.pi * radii**2) == pytest.approx(g.mean_area[c], rel=0.03)
        # area is uniform in d: half of the class's area lies below the middle diameter
        mid = 0.5 * (g.d_min[c] + g.d_max[c])
        assert np.sum(radii[d < mid] ** 2) / np.sum(radii**2) == pytest.approx(0.5, abs=0.03)
    all_r = np.concatenate(streams)
    assert achieved_shares(all_r, g) == pytest.approx(g.share, rel=0.05)


def test_class_of_bounds():
    g = parse_grading(PAPER, "c", "g")
    d = np.array([0.35e-3, 0.49e-3, 0.5e-3, 1.999e-3, 2e-3, 2.1e-3, 0.2e-3])
    assert class_of(d, g).tolist() == [0, 0, 1, 2, 2, -1, -1]
