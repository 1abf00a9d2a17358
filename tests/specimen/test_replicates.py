"""Replicates of a diameter: turned loading axes, other centres, their names and the refusals."""

import h5py
import numpy as np
import pytest

from ctdem import specimen
from ctdem.cli import main
from ctdem.config import defaults, validate_config
from ctdem.errors import InputError
from ctdem.formats.assembly import Assembly
from ctdem.specimen.cut import cut_disc, rotate_assembly
from ctdem.specimen.replicates import (
    Replicate,
    auto_centers,
    find_replicate,
    pack_seeds,
    parse_name,
    specimen_name,
    specimen_names,
)

D = 18e-3  # the disc fixture of tests/specimen/conftest.py
ROUND_OFF_M = 1e-15  # a turn of coordinates of ~1e-2 m: a few ulps (2e-18 m each)
GRID_RTOL = 0.05**2  # (h / r)^2 of the union rule's grid h = 0.05 min r (ctdem.pack.clusters)


def _config(**spec):
    config = defaults()
    config["specimen"].update(spec)
    return validate_config(config)


def test_a_turned_cut_equals_the_cut_of_the_turned_assembly(assembly):
    angle = np.radians(37.0)
    center = (11e-3, 12e-3)
    turned_cut = cut_disc(assembly, D, center, angle=angle)
    cut_of_turned = cut_disc(rotate_assembly(assembly, -angle, center), D, center)
    assert turned_cut.n == cut_of_turned.n
    np.testing.assert_allclose(turned_cut.x, cut_of_turned.x, rtol=0, atol=ROUND_OFF_M)
    np.testing.assert_allclose(turned_cut.y, cut_of_turned.y, rtol=0, atol=ROUND_OFF_M)
    np.testing.assert_array_equal(turned_cut.r, cut_of_turned.r)
    np.testing.assert_array_equal(turned_cut.cluster, cut_of_turned.cluster)
    # the clusters' bodies: the union rule integrates on an axis-aligned grid of spacing
    # h = 0.05 min r (ctdem.pack.clusters), which does not turn with the spheres: the same
    # body within a grid cell (centroid), and mass and inertia within (h / r)^2 <= 2.5e-3,
    # the order of a grid's relative error on an area bounded by circles
    h = 0.05 * turned_cut.r.min()
    for a, b in ((turned_cut.cluster_x, cut_of_turned.cluster_x),
                 (turned_cut.cluster_y, cut_of_turned.cluster_y)):
        np.testing.assert_allclose(a, b, rtol=0, atol=h)
    np.testing.assert_allclose(turned_cut.cluster_mass, cut_of_turned.cluster_mass,
                               rtol=GRID_RTOL)
    np.testing.assert_allclose(turned_cut.cluster_inertia, cut_of_turned.cluster_inertia,
                               rtol=GRID_RTOL)


def test_the_turned_loading_axis_becomes_the_vertical():
    # three spheres on the diameter at 30 degrees from the vertical (counter-clockwise)
    axis = np.array([-np.sin(np.radians(30.0)), np.cos(np.radians(30.0))])
    d = np.array([-4e-3, 0.0, 4e-3])
    r = np.full(3, 0.5e-3)
    asm = Assembly(axis[0] * d, axis[1] * d, r, np.ones(3, np.uint8), np.full(3, -1, np.int32),
                   *(np.zeros(0),) * 4, 2600.0, 1e-3, "union",
                   {"field_m": [-5e-3, -5e-3, 5e-3, 5e-3]})
    disc = cut_disc(asm, 10e-3, (0.0, 0.0), angle=np.radians(30.0))
    np.testing.assert_allclose(disc.x, 0.0, atol=ROUND_OFF_M)
    np.testing.assert_allclose(disc.y, d, atol=ROUND_OFF_M)


def _datasets(path):
    with h5py.File(path) as h5:
        out = {}
        h5.visititems(lambda name, obj: out.__setitem__(name, obj[()])
                      if isinstance(obj, h5py.Dataset) else None)
        return out


def test_angle_zero_is_the_single_specimen_bit_for_bit(tmp_path, assembly_file):
    specimen.run(assembly_file, tmp_path / "plain.h5", defaults(), diameter_m=D)
    specimen.run(assembly_file, tmp_path / "zero.h5", defaults(), diameter_m=D, angle_deg=0.0,
                 replicate=0)
    plain, zero = _datasets(tmp_path / "plain.h5"), _datasets(tmp_path / "zero.h5")
    assert plain.keys() == zero.keys()
    for name in plain:
        assert plain[name].tobytes() == zero[name].tobytes(), name
    with h5py.File(tmp_path / "zero.h5") as h5:
        assert h5.attrs["replicate"] == 0 and h5.attrs["angle_deg"] == 0.0
        assert h5.attrs["seed"] == defaults()["pack"]["seed"]
        np.testing.assert_allclose(h5.attrs["center_m"], [11e-3, 12e-3])


def test_two_angles_give_different_specimens_of_the_same_statistics(tmp_path, assembly_file):
    a = specimen.run(assembly_file, tmp_path / "a.h5", defaults(), diameter_m=D)
    b = specimen.run(assembly_file, tmp_path / "b.h5", defaults(), diameter_m=D, angle_deg=90.0,
                     replicate=1)
    body_a, body_b = a.asm.phase != 3, b.asm.phase != 3
    # the same disc is cut (only the poles' cleaning and seats follow the loading axis)
    assert abs(int(body_a.sum()) - int(body_b.sum())) <= 0.05 * body_a.sum()
    radius = np.sort(a.asm.r[body_a]), np.sort(b.asm.r[body_b])
    assert np.median(radius[0]) == pytest.approx(np.median(radius[1]), rel=0.05)
    # ... but loaded along another diameter: the particle positions differ
    assert not np.allclose(np.sort(a.asm.y[body_a])[:50], np.sort(b.asm.y[body_b])[:50])
    with h5py.File(tmp_path / "b.h5") as h5:
        assert h5.attrs["angle_deg"] == 90.0 and h5.attrs["replicate"] == 1


def test_names_parse_back():
    for rep in (Replicate(45.0), Replicate(45.0, 60.0, None, 0), Replicate(22.5, 22.5, 3, 7),
                Replicate(30.0, 157.25, None, 12)):
        assert parse_name(specimen_name(rep))[:4] == rep[:4]
    assert specimen_name(Replicate(45.0, 60.0, None, 0)) == "D45_a060_s0"
    assert specimen_name(Replicate(45.0, 0.0, 1, 0)) == "D45_a000_c1_s0"


def test_one_replicate_keeps_todays_names_and_n_give_angles_k_180_over_n():
    assert specimen_names(defaults()) == ["D25", "D35", "D45"]
    names = specimen_names(_config(diameters_mm=[20, 30], replicates=[3, 1]))
    assert names == ["D20_a000_s0", "D20_a060_s0", "D20_a120_s0", "D30"]
    assert [parse_name(n).angle_deg for n in names[:3]] == [0.0, 60.0, 120.0]


def test_seeds_name_other_matrices_around_the_same_grains():
    config = _config(diameters_mm=[20, 30], replicates=[3, 1], replicate_seeds=[0, 4, 2])
    # a seed list alone keeps the angle 0; the pack seed's replicate of D30 keeps its name
    assert specimen_names(config) == ["D20_a000_s0", "D20_a000_s4", "D20_a000_s2", "D30"]
    assert pack_seeds(config) == [4, 2]
    assert find_replicate(config, "D20_a000_s4").seed == 4
    both = _config(diameters_mm=[20], replicates=2, replicate_angles_deg=[0, 90],
                   replicate_seeds=[3, 3])
    assert specimen_names(both) == ["D20_a000_s3", "D20_a090_s3"]
    assert pack_seeds(both) == [3]
    assert pack_seeds(_config(replicates=3)) == []
    with pytest.raises(InputError, match="replicate_seeds"):
        specimen_names(_config(diameters_mm=[20], replicates=3, replicate_seeds=[1, 2]))


def test_distinct_seeds_give_each_replicate_its_own_axis_and_matrix_for_any_n():
    """replicate_seeds: distinct is replicate k at k 180/n degrees from pack seed + k, so
    raising the replicates needs no longer lists; one replicate keeps its plain name."""
    config = _config(diameters_mm=[20, 30], replicates=[3, 1], replicate_seeds="distinct")
    config["pack"]["seed"] = 5
    assert specimen_names(config) == ["D20_a000_s5", "D20_a060_s6", "D20_a120_s7", "D30"]
    assert pack_seeds(config) == [6, 7]
    ten = _config(diameters_mm=[20], replicates=10, replicate_seeds="distinct")
    assert [(r.angle_deg, r.seed) for r in map(parse_name, specimen_names(ten))] == \
        [(18.0 * k, k) for k in range(10)]
    listed = _config(diameters_mm=[20], replicates=2, replicate_angles_deg=[30, 45],
                     replicate_seeds="distinct")
    assert specimen_names(listed) == ["D20_a030_s0", "D20_a045_s1"]


def test_auto_centres_lie_inside_the_field_centre_first():
    field = [0.0, 0.0, 50e-3, 60e-3]
    centres = auto_centers(field, 45e-3, 5e-3)
    # centres may move 2.5 mm in x and 7.5 mm in y: x = 25 mm, y = 30, 25, 35 mm
    assert centres == [pytest.approx((25e-3, 30e-3)), pytest.approx((25e-3, 35e-3)),
                       pytest.approx((25e-3, 25e-3))]
    assert auto_centers(field, 55e-3, 5e-3) == []


def test_replicates_that_do_not_fit_exit_2_with_one_line(tmp_path, assembly_file, capsys):
    config = tmp_path / "config.yaml"
    config.write_text("specimen:\n  replicate_centers_mm: auto\n"
                      "  replicate_center_spacing_mm: 2.0\n")
    # an 18 mm disc in the 22 x 24 mm field moves 2 mm in x and 3 mm in y: 3 x 3 centres
    ok = main(["cut", str(assembly_file), "--diameter-mm", "18", "--center-index", "8",
               "-o", str(tmp_path / "c8.h5"), "--config", str(config)])
    assert ok == 0
    with h5py.File(tmp_path / "c8.h5") as h5:
        x, y = h5.attrs["center_m"]
    assert abs(x - 11e-3) <= 2e-3 + 1e-12 and abs(y - 12e-3) <= 3e-3 + 1e-12
    capsys.readouterr()
    code = main(["cut", str(assembly_file), "--diameter-mm", "18", "--center-index", "9",
                 "-o", str(tmp_path / "c9.h5"), "--config", str(config)])
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert len(err.splitlines()) == 1
    assert "9 discs of D = 18 mm fit in the 22 x 24 mm field at (11, 12)" in err
    assert "10 asked" in err
    assert not (tmp_path / "c9.h5").exists()


def test_cut_cli_turns_the_loading_axis(tmp_path, assembly_file):
    assert main(["cut", str(assembly_file), "--diameter-mm", "18", "--angle-deg", "45",
                 "-o", str(tmp_path / "a45.h5")]) == 0
    with h5py.File(tmp_path / "a45.h5") as h5:
        assert h5.attrs["angle_deg"] == 45.0
