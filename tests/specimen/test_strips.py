"""Bearing strips (EN 12390-6, ASTM C496): a soft layer bedded on the disc's surface."""

import h5py
import numpy as np
import pytest

from ctdem.config import defaults, validate_config
from ctdem.dem.scene import load_specimen
from ctdem.specimen.build import make_specimen, stiffness_factor
from ctdem.specimen.loading import LOADING_BODIES, add_loading
from loading_helpers import cut_with, round_disc

D = 18e-3  # the disc fixture of tests/specimen/conftest.py
R = D / 2
RS = 0.1e-3  # strip sphere radius
CLOSED_FORM_M = 1e-12  # sums of a few terms of ~1e-2 m: far above round-off, far below r_s


def _strips(asm, width=D / 4, thickness=1e-3):
    return add_loading(asm, D, "strips", strip_width=width, strip_thickness=thickness,
                       plate_sphere_radius=RS)


@pytest.mark.parametrize("width", [D / 6, D / 4, D / 2])
def test_a_thick_strip_beds_onto_the_round_disc_every_sphere_touching(width):
    # each sphere sinks onto the circle: its centre at sqrt((R + r)^2 - x^2), the sagitta of
    # the strip's edge (R (1 - cos 30 deg) = 1.2 mm at b = D / 2) within the 2 mm
    asm, top, bottom = _strips(round_disc(R), width=width, thickness=2e-3)
    for ids, sign in ((top, 1.0), (bottom, -1.0)):
        expected = sign * np.sqrt((R + RS) ** 2 - asm.x[ids] ** 2)
        np.testing.assert_allclose(asm.y[ids], expected, rtol=0, atol=CLOSED_FORM_M)
        span = asm.x[ids].max() - asm.x[ids].min() + 2 * RS
        assert span == pytest.approx(width, abs=2 * RS)
    np.testing.assert_array_equal(asm.x[top], asm.x[bottom])


def test_a_thin_strip_fills_no_hollow_deeper_than_its_thickness():
    width, thickness = D / 2, 0.1e-3
    asm, top, _ = _strips(round_disc(R), width=width, thickness=thickness)
    sag = (R + RS) - np.sqrt((R + RS) ** 2 - asm.x[top] ** 2)  # depth of the circle below the row
    touching = sag <= thickness
    assert touching.any() and (~touching).any()
    np.testing.assert_allclose(asm.y[top][touching], R + RS - sag[touching], rtol=0,
                               atol=CLOSED_FORM_M)
    np.testing.assert_allclose(asm.y[top][~touching], R + RS - thickness, rtol=0,
                               atol=CLOSED_FORM_M)
    gap = np.hypot(asm.x[top], asm.y[top]) - R - RS
    assert np.all(gap[~touching] > 0)


def test_on_a_cut_disc_each_strip_sphere_touches_or_sank_its_thickness(disc):
    thickness = 1e-3
    asm, top, bottom = _strips(disc, thickness=thickness)
    flat, ftop, fbottom = add_loading(disc, D, "plates", plate_width=D / 4,
                                      plate_sphere_radius=RS)
    for ids, flat_ids, sign in ((top, ftop, 1.0), (bottom, fbottom, -1.0)):
        gaps = np.array([np.min(np.hypot(disc.x - asm.x[k], disc.y - asm.y[k]) - disc.r
                                - asm.r[k]) for k in ids])
        assert gaps.min() >= -CLOSED_FORM_M  # no overlap
        depth = sign * (flat.y[flat_ids] - asm.y[ids])  # below the flat row touching first
        assert np.all(depth >= -CLOSED_FORM_M) and np.all(depth <= thickness + CLOSED_FORM_M)
        sank_fully = np.isclose(depth, thickness, rtol=0, atol=CLOSED_FORM_M)
        np.testing.assert_allclose(gaps[~sank_fully], 0.0, rtol=0, atol=CLOSED_FORM_M)
        # the flat plate of the same width bears on one or two spheres, the strip on many
        flat_gaps = np.array([np.min(np.hypot(disc.x - flat.x[k], disc.y - flat.y[k])
                                     - disc.r - flat.r[k]) for k in flat_ids])
        assert np.sum(gaps <= CLOSED_FORM_M) > 3 * np.sum(flat_gaps <= CLOSED_FORM_M)


def test_strips_are_as_stiff_as_the_matrix_unless_told(disc):
    cfg = dict(defaults()["specimen"], loading="strips")
    assert cfg["stiffness_factor"] is None
    assert stiffness_factor(cfg) == LOADING_BODIES["strips"].stiffness_factor == 1.0
    assert stiffness_factor(dict(cfg, loading="rod")) == 10.0
    assert stiffness_factor(dict(cfg, stiffness_factor=0.2)) == 0.2
    spec = make_specimen(disc, D, dict(cfg, strip_width_fraction=0.5))
    rs = 0.5e-3 * cfg["plate_sphere_diameter_mm"]
    span = spec.asm.x[spec.top].max() - spec.asm.x[spec.top].min() + 2 * rs
    assert span == pytest.approx(0.5 * D, abs=2 * rs)
    assert spec.loading_kind == "strips" and spec.stiffness_factor == 1.0


def test_cut_with_strips_writes_a_specimen_the_solver_loads(tmp_path, assembly_file):
    code, out = cut_with(assembly_file, tmp_path, "specimen:\n  loading: strips\n", "strips")
    assert code == 0
    with h5py.File(out) as h5:
        assert h5["loading"].attrs["kind"] == "strips"
        assert h5["loading"].attrs["stiffness_factor"] == 1.0
        assert h5["loading"].attrs["top_contacts"] >= 3  # a flat plate: one or two
        assert h5["loading"].attrs["bottom_contacts"] >= 3
    scene = load_specimen(out, defaults()["material"])
    assert scene.loading_kind == "strips"


def test_a_strip_wider_than_the_disc_exits_2_with_one_line(tmp_path, assembly_file, capsys):
    capsys.readouterr()
    code, out = cut_with(assembly_file, tmp_path,
                         "specimen:\n  loading: strips\n  strip_width_fraction: 1.2\n", "wide")
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and "strip_width_fraction" in err
    assert not out.exists()


def test_under_load_a_bedded_strip_spreads_the_load_over_its_width_as_a_rigid_disc_dictates():
    """The load spread of a strip on a rigid disc: fn_k = kn delta cos(theta_k).

    The disc is one sphere of radius R (rigid), the strips bedded on it, every strip sphere
    touching at the start; the top strip moves down by a small delta relative to the disc, so
    each contact's overlap is delta projected on its normal, delta cos(theta_k), with
    sin(theta_k) = x_k / (R + r) and the same kn for every pair: the normal forces fall off
    as cos(theta_k) across the strip.  A flat plate of the same width on the same disc
    bears on the few middle spheres its travel reaches past the disc's curvature.
    """
    from ctdem.dem.driver import prepare
    from ctdem.dem.scene import build_scene, materials_from_config

    cfg = validate_config({"dem": {"control": "velocity", "velocity_m_s": 0.01}})
    spread = {}
    for kind, options in (("strips", dict(strip_width=D / 4, strip_thickness=2e-3)),
                          ("plates", dict(plate_width=D / 4))):
        asm, top, bottom = add_loading(round_disc(R), D, kind, plate_sphere_radius=RS,
                                       **options)
        scene = build_scene(asm.x, asm.y, asm.r, asm.phase, asm.cluster,
                            materials=materials_from_config(cfg["material"], 1.0),
                            top=top, bottom=bottom, diameter_m=D, thickness_m=1e-3,
                            loading_kind=kind)
        state = prepare(scene, cfg)
        state.run(200)
        it = state.inter
        live = it["state"] != 0  # interactions in contact
        i, j, fn = it["i"][live], it["j"][live], it["fn"][live]
        on_top = np.isin(i, top) | np.isin(j, top)
        loader = np.where(np.isin(i, top), i, j)[on_top]
        force = np.abs(fn[on_top])
        spread[kind] = (asm.x[loader], force, top.size)
    x, force, spheres = spread["strips"]
    assert x.size == spheres and np.all(force > 0)  # every strip sphere bears
    cos_theta = np.sqrt(1.0 - (x / (R + RS)) ** 2)
    middle = force[np.argmin(np.abs(x))]
    np.testing.assert_allclose(force / middle, cos_theta, rtol=1e-3)
    _, force_plate, plate_spheres = spread["plates"]
    assert np.count_nonzero(force_plate > 0) < plate_spheres / 3
