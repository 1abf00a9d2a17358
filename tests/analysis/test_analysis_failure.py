"""The failure mode on constructed bond maps: a central split, crushing under the loaders, both.

Each map is placed with make_sim(breaks=...) on a disc of D = 50 mm (particle radius 1 mm, so
a 0.1 R half-width line holds broken bonds in every 0.2 R bin of y) and analysed from the
file; the shares are those the map implies, counted here from the bonds' midpoints with
regions that lie well inside the classifier's (no bond near a boundary decides a test).
"""

import math

import numpy as np
import pytest

import ctdem.analysis
from ctdem.analysis import failure
from ctdem.analysis.metrics import analyze
from ctdem.config import defaults, load_schema
from ctdem.formats.metrics import load_metrics
from ctdem.formats.sim import load_sim
from simfactory import both, central_line, loader_clusters, make_sim, on_line, under_loaders


def rod_shares(mx, my, R):
    """A rod-loaded disc of the sample (BENCHMARKS.md, failure mode: D = 45 mm under the rod,
    15 % of the damage up to the peak in the contact zones): the middle of the line and, beside
    it, a sixth as many bonds under the loaders up to the peak, then the whole line."""
    cls = central_line(mx, my, R)
    centre = np.flatnonzero(cls == 1)
    loader = np.flatnonzero(under_loaders(mx, my, R) & (cls == 0))
    cls[loader[:round(centre.size * 15 / 85)]] = 1
    return cls


def long_split(mx, my, R):
    """The sample's strip-loaded splits: up to the peak the line breaks over |y| < 0.78 R (the
    split's tension reaches that far, Hondros), every other bond beside it at 0.6-0.78 R
    (|x| < 0.3 R) and a few bonds beyond 0.85 R; the rest of the line after."""
    line = on_line(mx, my, R)
    cls = np.where(line, 2, 0)
    cls[line & (np.abs(my) < 0.78 * R)] = 1
    beside = np.flatnonzero(~line & (np.abs(mx) < 0.3 * R) & (np.abs(my) > 0.6 * R)
                            & (np.abs(my) < 0.78 * R))
    cls[beside[::2]] = 1
    pole = np.flatnonzero(line & (np.abs(my) > 0.85 * R))
    cls[pole[::4]] = 1
    return cls


def gapped_line(mx, my, R):
    """The central line with the bin 0.2 R <= y < 0.4 R left intact."""
    cls = central_line(mx, my, R)
    cls[(my >= 0.2 * R) & (my < 0.4 * R)] = 0
    return cls


def late_line(mx, my, R):
    """Nothing broken up to the peak; the whole line after it."""
    return np.where(on_line(mx, my, R), 2, 0)


def _run(tmp_path, breaks, crack_x_mm=0.0):
    sim = tmp_path / "sim.h5"
    known = make_sim(sim, D_mm=50.0, breaks=breaks, crack_x_mm=crack_x_mm)
    ctdem.analysis.run(sim, tmp_path / "metrics.json", defaults())
    return load_metrics(tmp_path / "metrics.json"), known


def _counts(known, region):
    """Bonds broken up to the peak: all of them, and those in ``region(mx, my, R)``."""
    mx, my = known["bond_mid_m"]
    pre = known["break_class"] == 1
    return int(pre.sum()), int(np.sum(pre & region(mx, my, 0.5 * known["D_mm"] / 1e3)))


@pytest.mark.parametrize("breaks, mode, central, loader, bins", [
    (central_line, "central_split", 1.0, 0.0, failure.CRACK_BINS),
    (loader_clusters, "pole_crushing", 0.0, 1.0, 2),
])
def test_a_pure_map_gives_its_mode_and_all_its_damage_in_one_region(tmp_path, breaks, mode,
                                                                     central, loader, bins):
    m, known = _run(tmp_path, breaks)
    f = m["failure"]
    assert m["failure_mode"] == mode
    assert f["central_share_peak"] == central and f["loader_share_peak"] == loader
    assert f["broken_peak"] == int(np.sum(known["break_class"] == 1)) > 0
    assert f["broken_end"] == int(np.sum(known["break_class"] > 0))
    assert f["crack_bins_broken"] == bins and f["crack_bins"] == failure.CRACK_BINS
    assert f["crack_pole_to_pole"] is (bins == failure.CRACK_BINS)
    assert f["crack_strip_half_width_mm"] == pytest.approx(0.25 * 25.0, rel=1e-12)
    assert f["rule"] == failure.RULE


@pytest.mark.parametrize("breaks", [both, rod_shares])
def test_loader_damage_beside_a_full_crack_is_mixed_with_the_shares_the_map_implies(tmp_path,
                                                                                    breaks):
    m, known = _run(tmp_path, breaks)
    f = m["failure"]
    total, in_loaders = _counts(known, under_loaders)
    _, in_centre = _counts(known, lambda mx, my, R: on_line(mx, my, R) & (np.abs(my) < 0.5 * R))
    assert f["broken_peak"] == total
    assert f["loader_share_peak"] == in_loaders / total
    assert f["central_share_peak"] == in_centre / total
    assert f["loader_share_peak"] > failure.LOADER_AREA_SHARE  # the map's premise
    assert f["crack_pole_to_pole"] is True
    assert m["failure_mode"] == "mixed"


@pytest.mark.parametrize("crack_x_mm, mode", [(0.0, "central_split"), (3.0, "central_split"),
                                               (15.0, "mixed"), (-15.0, "mixed")])
def test_a_disc_that_opens_off_the_loaded_diameter_is_no_central_split(tmp_path, crack_x_mm,
                                                                       mode):
    """Bonds broken from pole to pole along x = 0, but the jump of ux across mid-height (the
    crack that opens) at crack_x_mm: within the strip |x| < 0.25 R = 6.25 mm the split is
    central, at 0.6 R (the sample's D30 disc at 60 deg opened at 0.64 R) it is not."""
    m, _ = _run(tmp_path, central_line, crack_x_mm)
    f = m["failure"]
    assert f["crack_pole_to_pole"] is True and f["loader_share_peak"] == 0.0
    assert f["opening_centre_mm"] == pytest.approx(crack_x_mm, abs=0.3)  # a tenth of the grid
    assert f["opening_central"] is (mode == "central_split")
    assert m["failure_mode"] == mode


def test_an_opening_not_located_leaves_the_broken_bonds_to_decide():
    """Without a located opening (no end snapshot with ux, or no jump) the rule is that of
    the broken bonds alone."""
    R, n = 1.0, 400
    y = np.linspace(-0.79, 0.79, n)
    x0, y0 = np.r_[np.zeros(n), np.full(n, 0.01)], np.r_[y, y]
    args = (x0, y0, np.arange(n), np.arange(n) + n, np.zeros(n, dtype=np.int64), 10, 2 * R)
    f = failure.classify(*args)
    assert f["failure_mode"] == "central_split"
    assert f["failure"]["opening_centre_mm"] is None and f["failure"]["opening_central"] is None
    assert failure.classify(*args, opening_centre_m=0.5)["failure_mode"] == "mixed"
    assert failure.classify(*args, opening_centre_m=-0.2)["failure_mode"] == "central_split"


def test_the_rod_shares_are_not_a_central_split(tmp_path):
    m, _ = _run(tmp_path, rod_shares)
    f = m["failure"]
    assert f["loader_share_peak"] == pytest.approx(15 / 100, abs=0.02)  # rounding of counts
    assert f["crack_pole_to_pole"] is True
    assert m["failure_mode"] == "mixed"


def test_a_split_whose_crack_nears_the_loaders_before_the_peak_is_central(tmp_path):
    m, known = _run(tmp_path, long_split)
    f = m["failure"]
    total, in_zones = _counts(known, lambda mx, my, R: np.abs(my) > 0.85 * R)
    _, towards_poles = _counts(known, lambda mx, my, R: np.abs(my) > 0.6 * R)
    assert 0 < in_zones and f["loader_share_peak"] == in_zones / total
    assert f["loader_share_peak"] < failure.LOADER_AREA_SHARE
    # The map's premise: a quarter and more of the damage beyond 0.6 R, which a rule with
    # loader zones from 0.6 R (area share 0.285) would have called mixed.
    assert towards_poles / total > 0.285
    assert m["failure_mode"] == "central_split"


def test_a_gap_in_the_line_is_no_crack_from_pole_to_pole(tmp_path):
    m, _ = _run(tmp_path, gapped_line)
    f = m["failure"]
    assert f["crack_bins_broken"] == failure.CRACK_BINS - 1
    assert f["crack_pole_to_pole"] is False
    assert f["central_share_peak"] == 1.0
    assert m["failure_mode"] == "mixed"


def test_a_split_without_damage_before_the_peak_is_central_with_undefined_shares(tmp_path):
    m, _ = _run(tmp_path, late_line)
    f = m["failure"]
    assert f["broken_peak"] == 0
    assert f["central_share_peak"] is None and f["loader_share_peak"] is None  # NaN in JSON
    assert m["failure_mode"] == "central_split"


def test_without_break_steps_the_run_is_unclassified(tmp_path):
    make_sim(tmp_path / "sim.h5")
    sim = load_sim(tmp_path / "sim.h5")
    del sim.bonds["break_step"]
    m = analyze(sim)
    assert m["failure_mode"] == failure.UNCLASSIFIED and m["failure"] == {}


def test_the_loader_zones_cover_their_closed_form_share_of_the_disc():
    # Two circular segments of height 0.2 R: 2 (acos 0.8 - 0.8 * 0.6) / pi.
    assert failure.LOADER_AREA_SHARE == pytest.approx(2 * (math.acos(0.8) - 0.48) / math.pi,
                                                      rel=1e-15)
    rng = np.random.default_rng(0)
    xy = rng.uniform(-1.0, 1.0, (400_000, 2))
    inside = xy[np.hypot(xy[:, 0], xy[:, 1]) < 1.0]
    # Monte Carlo: 3 standard errors of a share p over n points, sqrt(p (1 - p) / n) ~ 8e-4.
    share = np.mean(np.abs(inside[:, 1]) > failure.LOADER_ZONE_FROM)
    assert share == pytest.approx(failure.LOADER_AREA_SHARE, abs=3e-3)


def test_crack_bins_count_only_the_central_strip_within_the_span():
    R = 1.0
    x = [0.0, 0.3, 0.0, 0.0, 0.1]  # in, outside the strip, above the span, in, in
    y = [-0.75, 0.0, 0.85, 0.05, 0.79]
    assert failure.crack_bins_broken(x, y, R).tolist() == [1, 0, 0, 0, 1, 0, 0, 1]


def test_the_report_accepts_exactly_the_modes_the_classifier_gives():
    schema = load_schema()["properties"]["report"]["properties"]["fit_failure_modes"]
    assert schema["items"]["enum"] == [*failure.MODES, failure.UNCLASSIFIED]
    assert schema["default"] == ["central_split"]
