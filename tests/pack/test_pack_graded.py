"""Graded resolution (pack.graded): the fine grading only in a central vertical band."""

import h5py
import numpy as np
import pytest

from ctdem import pack
from ctdem.config import defaults, validate_config
from ctdem.errors import InputError
from ctdem.pack.front import front_pack
from ctdem.pack.grading import clipped, parse_grading
from ctdem.pack.phasemap import pack_phase_map, pixel_domain
from ctdem.pack.quality import graded_report, packing_report
from ctdem.pack.random import pack_random, random_domain
from pack_helpers import ellipse_map, write_phases

D_MIN_OUT = 0.7e-3


def _with_band(pack_cfg, **graded):
    return dict(pack_cfg, graded=dict(pack_cfg["graded"], **graded))


@pytest.fixture(scope="module")
def config():
    return defaults()


@pytest.fixture(scope="module")
def phase_map():
    """24 x 40 mm, wide enough for lines 2 coarse diameters beyond an 8 mm band."""
    phase, label, p = ellipse_map(rows=120, cols=200, n_grains=10, n_voids=2)
    phase[:, :6][label[:, :6] == 0] = 255  # a strip outside the specimen
    return phase, label, p


@pytest.fixture(scope="module")
def ct_pair(phase_map, config):
    """The phase map packed without and with an 8 mm band (centre: the field's, 20 mm)."""
    phase, label, p = phase_map
    plain = pack_phase_map(phase, label, p, config["pack"])
    graded = pack_phase_map(phase, label, p, _with_band(config["pack"], band_width_mm=8.0))
    return plain, graded


@pytest.fixture(scope="module")
def random_pair(config):
    """A random D = 40 mm disc without and with a 10 mm band."""
    plain = pack_random(40e-3, config["pack"])
    graded = pack_random(40e-3, _with_band(config["pack"], band_width_mm=10.0))
    return plain, graded


def _gradings(config, key):
    """The band's grading (random: its matrix part) and the coarse one outside."""
    if key == "random":
        grading = parse_grading(config["pack"]["random"]["grading"], "test", key)
        return clipped(grading, d_max=2e-3), clipped(grading, d_min=D_MIN_OUT)
    grading = parse_grading(config["pack"]["matrix_grading"], "test", key)
    return grading, clipped(grading, d_min=D_MIN_OUT)


def _covered(asm, x, y_half):
    """Share of the vertical line at ``x``, ``|y| < y_half`` about the spheres' mid-height,
    that lies inside a sphere."""
    ys = np.mean(asm.y) + np.linspace(-y_half, y_half, 2001)
    hit = np.abs(asm.x - x) < asm.r
    chord = np.sqrt(asm.r[hit] ** 2 - (asm.x[hit] - x) ** 2)
    return float(np.mean(np.any(np.abs(ys[:, None] - asm.y[hit]) < chord, axis=1)))


def _check_edges(asm, rep):
    """No plane of missing contacts at the band edges (an edge between two walled passes
    gives about half the crossing contacts of the coarse packing beside it), no wall along
    the band's centre line."""
    assert rep["band_edge_spheres"] > 100 and rep["bulk_spheres"] > 100
    assert rep["band_edge_coordination"] >= 0.8 * rep["bulk_coordination"]
    assert rep["band_edge_contacts_per_mm"] >= 0.75 * rep["outside_contacts_per_mm"]
    assert rep["band_center_contacts_per_mm"] >= rep["band_edge_contacts_per_mm"]
    center_x = asm.attrs["graded_band_center_x_m"]
    beside = [_covered(asm, center_x + dx, 8e-3) for dx in (-1e-3, 1e-3)]
    assert _covered(asm, center_x, 8e-3) >= 0.9 * min(beside)


def _check_band(asm, width, center_x, tol, d_fine_min=0.35e-3):
    """Fine spheres in the band (reaching past its edge by at most the smallest diameter,
    their centres by at most their radius), only coarse ones wholly outside."""
    free = asm.cluster < 0
    offset = np.abs(asm.x - center_x)
    fine = free & (2 * asm.r < D_MIN_OUT * (1 - 1e-9))
    assert fine.any()
    assert np.all(offset[fine] + asm.r[fine] <= width / 2 + d_fine_min + tol + 1e-9)
    assert np.all(offset[fine] <= width / 2 + asm.r[fine] + tol + 1e-9)
    out = free & (offset - asm.r > width / 2 + tol)
    assert out.any()
    assert np.all(2 * asm.r[out] >= D_MIN_OUT * (1 - 1e-9))


def test_clipped_grading_drops_and_cuts_classes():
    fine = parse_grading([{"d_min_mm": 0.35, "d_max_mm": 0.5, "percent": 9.1},
                          {"d_min_mm": 0.5, "d_max_mm": 1.0, "percent": 30.3},
                          {"d_min_mm": 1.0, "d_max_mm": 2.0, "percent": 60.6}], "t", "g")
    coarse = clipped(fine, d_min=0.7e-3)
    assert np.allclose(coarse.d_min, [0.7e-3, 1.0e-3])
    assert np.allclose(coarse.d_max, [1.0e-3, 2.0e-3])
    assert np.allclose(coarse.share, np.array([30.3, 60.6]) / 90.9)
    top = clipped(fine, d_max=0.5e-3)
    assert np.allclose([top.d_min[0], top.d_max[0], top.share[0]], [0.35e-3, 0.5e-3, 1.0])
    with pytest.raises(InputError, match="outside_d_min_mm"):
        clipped(fine, d_min=2.0e-3, field="pack.graded.outside_d_min_mm")


def test_band_off_is_the_ungraded_packing(phase_map, config, ct_pair):
    phase, label, p = phase_map
    omitted = {k: v for k, v in config["pack"].items() if k != "graded"}
    again = pack_phase_map(phase, label, p, omitted)
    plain, _ = ct_pair
    for name in ("x", "y", "r", "phase", "cluster", "cluster_mass"):
        assert np.array_equal(getattr(again, name), getattr(plain, name))
    assert not any(k.startswith("graded") for k in plain.attrs)
    # random: exactly one front_pack of the grading, as without the option
    asm = pack_random(20e-3, omitted)
    grading = parse_grading(config["pack"]["random"]["grading"], "t", "g")
    x, y, r, _ = front_pack(random_domain(20e-3), grading, np.random.default_rng(0))
    assert np.array_equal(asm.x, x) and np.array_equal(asm.r, r)


def test_ct_band_holds_the_fine_spheres(ct_pair, phase_map, config):
    plain, graded = ct_pair
    phase, _, p = phase_map
    center_x = 0.5 * phase.shape[1] * p
    assert center_x == pytest.approx(20e-3)
    assert graded.attrs["graded_band_width_m"] == pytest.approx(8e-3)
    assert graded.attrs["graded_band_center_x_m"] == pytest.approx(center_x)
    assert graded.attrs["graded_outside_d_min_m"] == pytest.approx(D_MIN_OUT)
    _check_band(graded, 8e-3, center_x, 1e-3 * config["pack"]["boundary_tolerance_mm"])
    # the clusters are the same; only the matrix is coarser outside the band
    assert np.array_equal(graded.x[graded.cluster >= 0], plain.x[plain.cluster >= 0])
    assert graded.n < 0.8 * plain.n  # measured: 1025 of 1500 spheres (seeds 0-3: 0.68-0.69)
    rep = packing_report(graded, None, pixel_domain(phase == 1, p))
    assert rep["overlap_max"] <= 0.05
    assert rep["boundary_crossing_max_m"] <= 1e-3 * config["pack"]["boundary_tolerance_mm"] + 1e-9


def test_ct_band_edges_keep_their_contacts(ct_pair, config):
    _, graded = ct_pair
    rep = graded_report(graded, *_gradings(config, "matrix"))
    assert rep["band_spheres"] + rep["outside_spheres"] == np.count_nonzero(graded.cluster < 0)
    # measured, seeds 0-3: coordination 0.94-0.97 of the bulk's, crossing contacts 1.14-1.34
    # of those beside the band
    _check_edges(graded, rep)
    assert rep["grading_error_max"] <= 0.1


def test_random_band_centred_at_zero(random_pair, config):
    plain, graded = random_pair
    assert graded.attrs["graded_band_center_x_m"] == 0.0
    _check_band(graded, 10e-3, 0.0, 0.0, d_fine_min=0.1e-3)
    agg = graded.phase == 2
    assert agg.any() and np.all(2 * graded.r[agg] >= 2e-3)
    assert np.all(2 * graded.r[~agg] < 2e-3)
    assert np.all(np.hypot(graded.x, graded.y) + graded.r <= 20e-3 * (1 + 1e-9))
    # measured: 1214 of 2333 spheres (the ungraded D = 40 mm packing of seed 1 has holes)
    assert graded.n < 0.7 * plain.n
    assert packing_report(graded)["overlap_max"] <= 0.05
    rep = graded_report(graded, *_gradings(config, "random"))
    # measured, seeds 0-3: coordination 0.86-0.92, crossing contacts 0.88-1.56
    _check_edges(graded, rep)
    with pytest.raises(InputError, match="aggregate_min_diameter_mm"):
        pack_random(20e-3, _with_band(config["pack"], band_width_mm=5.0, outside_d_min_mm=2.0))


def test_pack_run_takes_the_disc_centre_and_writes_the_attrs(tmp_path, phase_map, config):
    phase, label, p = phase_map
    src = write_phases(tmp_path / "phases.h5", phase, label, p)
    cfg = dict(config, pack=_with_band(config["pack"], band_width_mm=6.0),
               specimen=dict(config["specimen"], center_mm=[9.0, 12.0]))
    out = tmp_path / "assembly.h5"
    asm, rep = pack.run(src, out, cfg)
    with h5py.File(out) as h5:
        assert h5.attrs["graded_band_width_m"] == pytest.approx(6e-3)
        assert h5.attrs["graded_band_center_x_m"] == pytest.approx(9e-3)
        assert h5.attrs["graded_outside_d_min_m"] == pytest.approx(D_MIN_OUT)
    assert rep["band_edge_coordination"] > 0 and rep["grading_outside"]
    _check_band(asm, 6e-3, 9e-3, 1e-3 * config["pack"]["boundary_tolerance_mm"])
    # an explicit centre wins over the disc's
    own = pack_phase_map(phase, label, p, _with_band(config["pack"], band_width_mm=6.0,
                                                     center_x_mm=14.0), band_center_x=9e-3)
    assert own.attrs["graded_band_center_x_m"] == pytest.approx(14e-3)


def test_pack_run_random_reports_the_band(tmp_path, config):
    cfg = dict(config, pack=_with_band(config["pack"], band_width_mm=6.0, center_x_mm=2.0))
    out = tmp_path / "random.h5"
    asm, rep = pack.run(None, out, cfg, diameter_m=24e-3)
    with h5py.File(out) as h5:
        assert h5.attrs["graded_band_center_x_m"] == pytest.approx(2e-3)
    assert rep["band_spheres"] > 0 and rep["outside_spheres"] > 0
    assert [g["d_max_mm"] for g in rep["grading"]] == pytest.approx([0.125, 2.0])
    assert rep["grading_all"] and rep["grading_outside"][0]["d_min_mm"] == pytest.approx(0.7)
    _check_band(asm, 6e-3, 2e-3, 0.0, d_fine_min=0.1e-3)


def test_config_takes_the_graded_keys_and_rejects_others():
    cfg = validate_config({"pack": {"graded": {"band_width_mm": 8, "outside_d_min_mm": 1.0,
                                               "center_x_mm": -3.5}}})
    assert cfg["pack"]["graded"] == {"band_width_mm": 8, "outside_d_min_mm": 1.0,
                                     "center_x_mm": -3.5}
    assert defaults()["pack"]["graded"] == {"band_width_mm": None, "outside_d_min_mm": 0.7,
                                            "center_x_mm": None}
    with pytest.raises(InputError, match="pack.graded"):
        validate_config({"pack": {"graded": {"band_width": 8}}})
    with pytest.raises(InputError, match="band_width_mm"):
        validate_config({"pack": {"graded": {"band_width_mm": 0}}})


def test_thickness_is_the_band_spheres_and_the_cut_moves_the_band_centre(ct_pair, config):
    """The default L is pack.thickness_mm's fixed 1 mm, graded or not; with it null, L is the
    mean diameter of the free spheres in the band."""
    from ctdem.pack.phasemap import default_thickness
    from ctdem.specimen.cut import cut_disc

    plain, graded = ct_pair
    assert plain.thickness == graded.thickness == 1e-3 * config["pack"]["thickness_mm"] == 1e-3
    free = graded.cluster < 0
    in_band = free & (np.abs(graded.x - graded.attrs["graded_band_center_x_m"]) < 4e-3)
    graded_L = default_thickness(graded.x, graded.r, graded.cluster, graded.attrs)
    plain_L = default_thickness(plain.x, plain.r, plain.cluster, plain.attrs)
    assert graded_L == pytest.approx(2 * graded.r[in_band].mean())
    # the band's spheres are the plain packing's sizes: L within 10 % of the ungraded L,
    # while the mean over every free sphere is far larger (coarse outside)
    assert graded_L == pytest.approx(plain_L, rel=0.1)
    assert 2 * graded.r[free].mean() > 1.15 * plain_L
    disc = cut_disc(graded, 20e-3, center=(18e-3, 12e-3))
    assert disc.attrs["graded_band_center_x_m"] == pytest.approx(
        graded.attrs["graded_band_center_x_m"] - 18e-3)
