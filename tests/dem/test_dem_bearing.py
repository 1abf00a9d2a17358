"""material.bearing_zone_*: F x strength on exactly the bonds in the zones, reported in sim.h5."""

import logging

import h5py
import numpy as np
import pytest

from ctdem.codes import PHASE_LOAD
from ctdem.config import validate_config
from ctdem.dem.driver import prepare, run_scene
from ctdem.dem.scene import materials_from_config
from ctdem.dem.synthetic import lattice_disc
from ctdem.errors import InputError

FAST = {"control": "velocity", "velocity_m_s": 0.05, "output_every_steps": 100,
        "progress_every_steps": 5000, "checkpoint_every_steps": 5000}
D_M = 0.012
# lattice rows lie at multiples of sqrt(3) r = 0.866 mm: H = 2 mm (|y| > 4 mm) and W = 1.2 mm
# fall between rows and columns, so the masks below do not hinge on round-off
H_MM, W_MM, F = 2.0, 1.2, 10.0


@pytest.fixture(scope="module")
def scene():
    cfg = validate_config({})
    return lattice_disc(D_M, 0.5e-3, materials_from_config(cfg["material"]), jitter=0.02,
                        seed=3, clusters=2)


def _config(**material):
    return validate_config({"material": material, "dem": FAST})


def _expected(scene, bonds, half_width_mm):
    """Bonds with both spheres of the disc at |y| > R - H (and |x| < W), from the positions."""
    inside = (np.abs(scene.y) > 0.5 * D_M - 1e-3 * H_MM) & (scene.phase != PHASE_LOAD)
    if half_width_mm is not None:
        inside &= np.abs(scene.x) < 1e-3 * half_width_mm
    return inside[bonds["i"]] & inside[bonds["j"]]


@pytest.mark.parametrize("half_width_mm", [None, W_MM])
def test_exactly_the_zone_bonds_get_f_times_their_strength(scene, half_width_mm, caplog):
    plain = prepare(scene, _config())
    with caplog.at_level(logging.WARNING, logger="ctdem.dem.bearing"):
        zoned = prepare(scene, _config(bearing_zone_mm=H_MM, bearing_zone_factor=F,
                                       bearing_zone_half_width_mm=half_width_mm))
    strong = _expected(scene, zoned.bonds, half_width_mm)
    assert np.array_equal(zoned.bonds["i"], plain.bonds["i"])
    assert np.array_equal(zoned.bonds["j"], plain.bonds["j"])
    assert 0 < strong.sum() < strong.size
    assert zoned.bearing_zone_bonds == int(strong.sum())
    for key in ("tensile_strength", "shear_cohesion"):
        np.testing.assert_array_equal(zoned.bonds[key][strong], F * plain.bonds[key][strong])
        np.testing.assert_array_equal(zoned.bonds[key][~strong], plain.bonds[key][~strong])
    for key in ("u0", "kn", "ks", "tanphi"):
        np.testing.assert_array_equal(zoned.bonds[key], plain.bonds[key])
    # the interaction list carries the new strengths of its bonds
    it = zoned.inter
    has = it["bond"] >= 0
    np.testing.assert_array_equal(it["an"][has], zoned.bonds["tensile_strength"][it["bond"][has]])
    np.testing.assert_array_equal(it["as_"][has], zoned.bonds["shear_cohesion"][it["bond"][has]])
    assert f"bearing zones: {int(strong.sum())} bonds within 2 mm" in caplog.text
    assert "the peak is not the plain material's" in caplog.text


def test_the_width_restriction_keeps_fewer_bonds(scene):
    whole = prepare(scene, _config(bearing_zone_mm=H_MM)).bearing_zone_bonds
    narrow = prepare(scene, _config(bearing_zone_mm=H_MM,
                                    bearing_zone_half_width_mm=W_MM)).bearing_zone_bonds
    assert 0 < narrow < whole


def test_off_gives_the_plain_arrays_bit_for_bit(scene, caplog):
    plain = prepare(scene, _config())
    with caplog.at_level(logging.WARNING, logger="ctdem.dem.bearing"):
        off = prepare(scene, _config(bearing_zone_factor=7.0, bearing_zone_half_width_mm=W_MM))
    assert off.bearing_zone_bonds == 0
    assert "bearing zones" not in caplog.text
    for key, value in plain.bonds.items():
        np.testing.assert_array_equal(off.bonds[key], value, err_msg=key)
    for key in ("an", "as_"):
        np.testing.assert_array_equal(off.inter[key], plain.inter[key])


@pytest.mark.parametrize("height_mm", [6.0, 7.5])
def test_a_zone_as_high_as_the_radius_is_refused(scene, height_mm):
    with pytest.raises(InputError, match="material.bearing_zone_mm") as err:
        prepare(scene, _config(bearing_zone_mm=height_mm))
    assert "\n" not in str(err.value)
    assert "not below the disc's radius 6 mm" in str(err.value)


@pytest.mark.parametrize("height_mm", [None, H_MM])
def test_sim_h5_reports_the_zones(scene, tmp_path, height_mm):
    cfg = _config(bearing_zone_mm=height_mm, bearing_zone_half_width_mm=W_MM)
    cfg["dem"]["max_steps"] = 200
    out = tmp_path / "sim.h5"
    run_scene(scene, cfg, out, progress=False)
    with h5py.File(out) as h5:
        attrs = dict(h5.attrs)
        bonds = {"i": h5["bonds/i"][()], "j": h5["bonds/j"][()]}
    if height_mm is None:
        assert (attrs["bearing_zone_m"], attrs["bearing_zone_factor"],
                attrs["bearing_zone_bonds"]) == (0.0, 1.0, 0)
    else:
        assert attrs["bearing_zone_m"] == pytest.approx(1e-3 * H_MM, rel=1e-15)
        assert attrs["bearing_zone_factor"] == F
        assert attrs["bearing_zone_half_width_m"] == pytest.approx(1e-3 * W_MM, rel=1e-15)
        assert attrs["bearing_zone_bonds"] == int(_expected(scene, bonds, W_MM).sum()) > 0
