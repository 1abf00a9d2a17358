"""Curved jaws (ISRM suggested method) as a loading body, and the flat rows kept as they were."""

import h5py
import numpy as np
import pytest

from ctdem.codes import KIND_BOTTOM, KIND_TOP
from ctdem.config import defaults
from ctdem.dem.scene import load_specimen
from ctdem.specimen.build import make_specimen
from ctdem.specimen.loading import LOADING_BODIES, add_loading, jaw_geometry
from loading_helpers import cut_with, round_disc

D = 18e-3  # the disc fixture of tests/specimen/conftest.py
R = D / 2
RS = 0.1e-3  # jaw sphere radius: 10 spheres or so over the 10 degree contact of an 18 mm disc
CLOSED_FORM_M = 1e-12  # sums of a few terms of ~1e-2 m: far above round-off, far below r_s


def _jaws(asm, **options):
    options = dict(dict(jaw_sphere_radius=RS), **options)
    return add_loading(asm, D, "jaws", **options)


@pytest.mark.parametrize("fraction, contact_deg", [(1.5, 10.0), (1.2, 20.0), (3.0, 6.0)])
def test_jaw_sphere_centres_lie_on_the_arc_of_radius_jaw_plus_sphere(fraction, contact_deg):
    asm, top, bottom = _jaws(round_disc(R), jaw_radius_fraction=fraction,
                             jaw_contact_deg=contact_deg)
    jaw_radius = fraction * R
    assert jaw_geometry(D, fraction, contact_deg)[0] == jaw_radius
    # the jaw's inner circle touches the round disc at its pole: centres at -+(R_j - R)
    for ids, centre_y in ((top, R - jaw_radius), (bottom, jaw_radius - R)):
        dist = np.hypot(asm.x[ids], asm.y[ids] - centre_y)
        np.testing.assert_allclose(dist, jaw_radius + RS, rtol=0, atol=CLOSED_FORM_M)
    assert top.size % 2 == 1 and np.any(asm.x[top] == 0.0)  # a sphere on the loaded diameter


@pytest.mark.parametrize("contact_deg", [10.0, 25.0])
def test_jaw_row_spans_the_contact_width(contact_deg):
    asm, top, bottom = _jaws(round_disc(R), jaw_contact_deg=contact_deg)
    width = 2 * R * np.sin(np.radians(contact_deg) / 2)
    assert jaw_geometry(D, 1.5, contact_deg)[1] == pytest.approx(width, rel=1e-15)
    for ids in (top, bottom):
        span = asm.x[ids].max() + RS - (asm.x[ids].min() - RS)
        assert span == pytest.approx(width, abs=CLOSED_FORM_M)
        # neighbours at most touch: no hole in the row wider than nothing
        order = np.argsort(asm.x[ids])
        steps = np.hypot(np.diff(asm.x[ids][order]), np.diff(asm.y[ids][order]))
        assert np.all(steps <= 2 * RS + CLOSED_FORM_M)
    np.testing.assert_array_equal(asm.x[top], asm.x[bottom])
    np.testing.assert_allclose(asm.y[top], -asm.y[bottom], rtol=0, atol=CLOSED_FORM_M)


def test_jaws_just_touch_a_constructed_disc_and_wrap_it(disc):
    # the round disc: the middle sphere touches the pole, the others lie off it by less than r_s
    asm, top, bottom = _jaws(round_disc(R))
    for ids in (top, bottom):
        gap = np.hypot(asm.x[ids], asm.y[ids]) - R - RS
        assert gap.min() == pytest.approx(0.0, abs=CLOSED_FORM_M)
        assert np.all(gap >= -CLOSED_FORM_M) and np.all(gap < RS)
    # the cut disc: no overlap, the nearest jaw sphere touches a disc sphere
    cut, top, bottom = _jaws(disc)
    for ids in (top, bottom):
        gaps = [np.min(np.hypot(disc.x - cut.x[k], disc.y - cut.y[k]) - disc.r - cut.r[k])
                for k in ids]
        assert min(gaps) == pytest.approx(0.0, abs=CLOSED_FORM_M)
        assert min(gaps) >= -CLOSED_FORM_M
        assert np.all(cut.phase[ids] == 3) and np.all(cut.cluster[ids] == -1)


def test_a_jaw_wraps_the_disc_closer_than_a_flat_plate_at_its_edges():
    width = 2 * R * np.sin(np.radians(10.0) / 2)
    jaw, jtop, _ = _jaws(round_disc(R))
    plate, ptop, _ = add_loading(round_disc(R), D, "plates", plate_width=width,
                                 plate_sphere_radius=RS)
    # same outer edges; the jaw's middle sphere touches the pole, the plate's nearest ones
    assert jaw.x[jtop].max() == pytest.approx(plate.x[ptop].max(), abs=CLOSED_FORM_M)
    assert jaw.y[jtop].max() == pytest.approx(R + RS, abs=CLOSED_FORM_M)
    plate_height = np.sqrt((R + RS) ** 2 - np.min(np.abs(plate.x[ptop])) ** 2)
    np.testing.assert_allclose(plate.y[ptop], plate_height, rtol=0, atol=CLOSED_FORM_M)
    edge_jaw = jtop[np.argmax(jaw.x[jtop])]
    edge_plate = ptop[np.argmax(plate.x[ptop])]
    # the jaw's edge sphere bends towards the disc by (R_j + r_s)(1 - cos theta) ...
    arc = 1.5 * R + RS
    sag = arc * (1 - np.cos(np.arcsin((width / 2 - RS) / arc)))
    assert jaw.y[edge_jaw] == pytest.approx(R + RS - sag, abs=CLOSED_FORM_M)
    assert jaw.y[edge_jaw] < plate.y[edge_plate]
    # ... so its gap to the disc there is smaller than the plate's: it wraps the disc
    gap_jaw = np.hypot(jaw.x[edge_jaw], jaw.y[edge_jaw]) - R - RS
    gap_plate = np.hypot(plate.x[edge_plate], plate.y[edge_plate]) - R - RS
    assert 0 <= gap_jaw < gap_plate


def test_rod_and_plates_specimens_are_unchanged_by_the_y_offsets(disc):
    """The flat rows, before the y offsets: a common height from the x offsets and radii."""
    for kind, options in (("rod", {}), ("plates", dict(plate_width=3e-3,
                                                       plate_sphere_radius=0.25e-3))):
        xs, ys, rk = LOADING_BODIES[kind].spheres(D, **options)
        assert np.all(ys == 0.0)
        asm, top, bottom = add_loading(disc, D, kind, **options)
        for ids, sign in ((top, 1.0), (bottom, -1.0)):
            best = -np.inf
            for xk, rkk in zip(xs, rk):  # the height as computed before the y offsets
                reach = disc.r + rkk
                dx = disc.x - xk
                near = np.abs(dx) < reach
                if near.any():
                    h = sign * disc.y[near] + np.sqrt(reach[near] ** 2 - dx[near] ** 2)
                    best = max(best, float(h.max()))
            np.testing.assert_array_equal(asm.y[ids], np.full(xs.size, sign * best))
            np.testing.assert_array_equal(asm.x[ids], xs)
            np.testing.assert_array_equal(asm.r[ids], rk)
        np.testing.assert_array_equal(asm.x[:disc.n], disc.x)
        np.testing.assert_array_equal(asm.y[:disc.n], disc.y)


def test_make_specimen_takes_the_jaw_options(disc):
    cfg = dict(defaults()["specimen"], loading="jaws", jaw_contact_deg=20.0)
    spec = make_specimen(disc, D, cfg)
    rs = 0.5e-3 * cfg["plate_sphere_diameter_mm"]  # jaw_sphere_diameter_mm null: the plate's
    assert np.all(spec.asm.r[spec.top] == rs)
    span = spec.asm.x[spec.top].max() - spec.asm.x[spec.top].min() + 2 * rs
    assert span == pytest.approx(2 * R * np.sin(np.radians(10.0)), abs=CLOSED_FORM_M)
    cfg["jaw_sphere_diameter_mm"] = 0.2
    spec = make_specimen(disc, D, cfg)
    assert np.all(spec.asm.r[spec.top] == 0.1e-3)
    assert spec.loading_kind == "jaws"


def test_cut_with_jaws_writes_a_specimen_the_solver_loads(tmp_path, assembly_file):
    code, out = cut_with(assembly_file, tmp_path,
                         "specimen:\n  loading: jaws\n  jaw_sphere_diameter_mm: 0.25\n", "jaws")
    assert code == 0
    with h5py.File(out) as h5:
        assert h5["loading"].attrs["kind"] == "jaws"
        top, bottom = h5["loading/top"][()], h5["loading/bottom"][()]
        assert h5["loading"].attrs["top_contacts"] >= 1
        assert h5["loading"].attrs["bottom_contacts"] >= 1
    assert top.size == bottom.size > 1 and top.size % 2 == 1
    scene = load_specimen(out, defaults()["material"])
    assert scene.loading_kind == "jaws"
    np.testing.assert_array_equal(np.sort(scene.top), np.sort(top))
    np.testing.assert_array_equal(np.sort(scene.bottom), np.sort(bottom))
    assert np.all(scene.kind[top] == KIND_TOP) and np.all(scene.kind[bottom] == KIND_BOTTOM)


def test_an_unknown_loading_exits_2_with_one_line(tmp_path, assembly_file, capsys):
    capsys.readouterr()
    code, out = cut_with(assembly_file, tmp_path, "specimen:\n  loading: anvils\n", "anvils")
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1 and "specimen.loading" in err
    assert not out.exists()


def test_jaws_load_the_disc_in_a_few_hundred_steps(tmp_path, assembly_file):
    from ctdem.config import validate_config
    from ctdem.dem.driver import run_scene

    code, out = cut_with(assembly_file, tmp_path, "specimen:\n  loading: jaws\n", "jaws")
    assert code == 0
    cfg = validate_config({"dem": {"control": "velocity", "velocity_m_s": 0.05,
                                   "max_steps": 300, "output_every_steps": 50}})
    run_scene(load_specimen(out, cfg["material"]), cfg, tmp_path / "sim.h5")
    with h5py.File(tmp_path / "sim.h5") as h5:
        v_top, force = h5["series/v_top"][()], h5["series/P"][()]
    assert v_top[-1] > 0  # the top jaw moved into the disc ...
    assert force[-1] > 0  # ... and the disc pushes back on it: the jaw bears on the disc
