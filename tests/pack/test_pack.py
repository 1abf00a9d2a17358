"""Packing a phase map: clusters, matrix grading, overlaps, boundaries, coordination, files."""

import h5py
import numpy as np
import pytest

from ctdem import pack
from ctdem.config import defaults
from ctdem.errors import InputError
from ctdem.formats.assembly import read_assembly
from ctdem.pack import _kernels as K
from ctdem.pack.grading import parse_grading
from ctdem.pack.phasemap import pack_phase_map, pixel_domain
from ctdem.pack.quality import contacts, outline_deviation, packing_report
from pack_helpers import ellipse_map, write_phases


@pytest.fixture(scope="session")
def config():
    return defaults()


@pytest.fixture(scope="session")
def phase_map():
    phase, label, p = ellipse_map(rows=120, cols=110, n_grains=7, n_voids=2)
    phase[:, :6][label[:, :6] == 0] = 255  # a strip outside the specimen
    return phase, label, p


@pytest.fixture(scope="session")
def packed(phase_map, config):
    phase, label, p = phase_map
    asm = pack_phase_map(phase, label, p, config["pack"])
    grading = parse_grading(config["pack"]["matrix_grading"], "c", "g")
    rep = packing_report(asm, grading, pixel_domain(phase == 1, p),
                         np.count_nonzero(phase == 1) * p * p)
    rep["outline"] = outline_deviation(asm, phase, label, p)
    return asm, rep


def test_every_grain_is_one_cluster_with_its_outline(packed, phase_map):
    asm, rep = packed
    phase, label, p = phase_map
    assert rep["clusters"] == label.max() == 7
    assert np.all(asm.phase[asm.cluster >= 0] == 2)
    assert np.all(asm.phase[asm.cluster < 0] == 1)
    assert np.allclose(asm.r[asm.cluster >= 0], 0.5e-3)
    assert rep["outline"] <= 0.5e-3  # within half a sphere (its radius)


def test_cluster_bodies_are_the_union_of_their_members(packed):
    asm, _ = packed
    from ctdem.pack.clusters import cluster_properties
    for c in range(asm.cluster_mass.size):
        m = asm.cluster == c
        mass, inertia, cx, cy = cluster_properties(asm.x[m], asm.y[m], asm.r[m], 2600.0)
        assert asm.cluster_mass[c] == pytest.approx(mass)
        assert asm.cluster_inertia[c] == pytest.approx(inertia)
        # overlapping members: the union is lighter than YADE's sum
        summed = np.sum(2600 * 4 / 3 * np.pi * asm.r[m] ** 3)
        assert asm.cluster_mass[c] < summed


def test_matrix_grading_within_five_percent(packed):
    _, rep = packed
    for row in rep["grading"]:
        assert row["relative_error"] <= 0.05, row


def test_no_overlaps_and_no_boundary_crossing(packed, phase_map, config):
    asm, rep = packed
    phase, _, p = phase_map
    assert rep["overlap_max"] <= 0.05
    tol = 1e-3 * config["pack"]["boundary_tolerance_mm"]
    assert rep["boundary_crossing_max_m"] <= tol + 1e-9
    # independent check on the pixels: the rim of every matrix sphere (shrunk by the
    # tolerance and half a pixel) lies on matrix pixels
    free = asm.cluster < 0
    t = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    rim = np.clip(asm.r[free] - tol - 0.5 * p, 0, None)
    px = asm.x[free, None] + rim[:, None] * np.cos(t)
    py = asm.y[free, None] + rim[:, None] * np.sin(t)
    cols = np.floor(px / p).astype(int)
    rows = phase.shape[0] - 1 - np.floor(py / p).astype(int)
    assert np.all(phase[rows, cols] == 1)
    assert np.all(asm.x[free] - asm.r[free] >= 6 * p - tol - 1e-12)  # none in the outside strip


def test_dense_and_coordinated(packed):
    _, rep = packed
    # the paper starts at 4.8-4.9; this 22 x 24 mm map is small (the 50 x 60 mm sample: 4.78)
    assert 4.6 <= rep["coordination"] <= 5.2
    assert rep["coordination"] <= rep["coordination_interior"]
    assert rep["filled_fraction"] > 0.72
    assert rep["density_per_mm2"] == pytest.approx(1.35, rel=0.15)


def test_deterministic_for_a_seed(phase_map, config, packed):
    phase, label, p = phase_map
    again = pack_phase_map(phase, label, p, config["pack"])
    asm, _ = packed
    assert np.array_equal(again.x, asm.x) and np.array_equal(again.r, asm.r)
    other = pack_phase_map(phase, label, p, config["pack"], seed=1)
    assert other.n != asm.n or not np.array_equal(other.x, asm.x)


def test_contact_kernel_matches_brute_force(packed):
    asm, _ = packed
    sel = slice(0, 400)
    x, y, r = asm.x[sel], asm.y[sel], asm.r[sel]
    i, j, gap = contacts(x, y, r, 1.25)
    d = np.hypot(x[:, None] - x[None], y[:, None] - y[None])
    ref = np.argwhere(np.triu(d < 1.25 * (r[:, None] + r[None]), 1))
    assert sorted(zip(i.tolist(), j.tolist())) == sorted(map(tuple, ref.tolist()))
    assert np.allclose(gap, d[i, j] - r[i] - r[j])


def test_surface_gaps_match_brute_force():
    rng = np.random.default_rng(0)
    x, y = rng.uniform(0, 1e-2, 50), rng.uniform(0, 1e-2, 50)
    r = rng.uniform(1e-4, 5e-4, 50)
    qx, qy = rng.uniform(0, 1e-2, 200), rng.uniform(0, 1e-2, 200)
    got = K.surface_gaps(qx, qy, x, y, r, 2e-3, -1e-3, -1e-3, 1e-3, 13, 13)
    ref = np.min(np.hypot(qx[:, None] - x, qy[:, None] - y) - r, axis=1)
    assert np.allclose(got, np.minimum(ref, 2e-3))


def test_assembly_file_follows_the_contract(tmp_path, phase_map, config):
    phase, label, p = phase_map
    src = write_phases(tmp_path / "phases.h5", phase, label, p)
    out = tmp_path / "assembly.h5"
    asm, rep = pack.run(src, out, config, report=tmp_path / "r.json")
    with h5py.File(out) as h5:
        assert h5["particles/x"].attrs["units"] == "m"
        assert h5["particles/phase"].dtype == np.uint8
        assert h5["particles/cluster"].dtype == np.int32
        assert h5["clusters/inertia"].attrs["units"] == "kg m^2"
        assert h5["clusters"].attrs["mass_rule"] == "union"
        assert h5.attrs["density_kg_m3"] == 2600
        assert h5.attrs["thickness_m"] > 0
    back = read_assembly(out)
    assert back.n == asm.n and np.array_equal(back.cluster, asm.cluster)
    assert (tmp_path / "r.json").is_file()
    assert rep["wall_s"] < 30


def test_yade_sum_option_sums_the_members(phase_map, config):
    phase, label, p = phase_map
    cfg = dict(config["pack"], mass_rule="yade_sum")
    asm = pack_phase_map(phase, label, p, cfg)
    assert asm.mass_rule == "yade_sum"
    for c in range(asm.cluster_mass.size):
        m = asm.cluster == c
        mi = 2600 * 4 / 3 * np.pi * asm.r[m] ** 3
        cx = np.sum(mi * asm.x[m]) / mi.sum()
        cy = np.sum(mi * asm.y[m]) / mi.sum()
        inertia = np.sum(0.4 * mi * asm.r[m] ** 2 + mi * ((asm.x[m] - cx) ** 2
                                                          + (asm.y[m] - cy) ** 2))
        assert asm.cluster_mass[c] == pytest.approx(mi.sum(), rel=1e-12)
        assert asm.cluster_inertia[c] == pytest.approx(inertia, rel=1e-12)


def test_pack_run_without_a_phase_map_needs_a_diameter(tmp_path):
    with pytest.raises(InputError, match="missing with --random"):
        pack.run(None, tmp_path / "a.h5", defaults())
    with pytest.raises(InputError, match="must be positive"):
        pack.run(None, tmp_path / "a.h5", defaults(), diameter_m=-1e-3)
    assert not (tmp_path / "a.h5").exists()
