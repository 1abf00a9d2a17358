"""Cutting discs from an assembly, loading bodies, CMOD gauge, and the CSV import."""

import h5py
import numpy as np
import pytest

from ctdem.clusters import cluster_properties
from ctdem.config import defaults
from ctdem.pack import pack_phase_map, read_assembly, write_assembly
from ctdem.specimen import (add_loading, cmod_gauge, cut_disc, import_csv, run_cut,
                            run_import)
from pack_helpers import ellipse_map

REFERENCE_CSV = "/work/shared/reference/yade-d07-seed2/specimen.csv"


@pytest.fixture(scope="session")
def assembly():
    phase, label, p = ellipse_map(rows=120, cols=110, n_grains=7, n_voids=1, seed=5)
    return pack_phase_map(phase, label, p, defaults()["pack"])


@pytest.fixture(scope="session")
def disc(assembly):
    return cut_disc(assembly, 18e-3)


def test_cut_keeps_whole_spheres_inside_the_disc(assembly, disc):
    assert np.all(np.hypot(disc.x, disc.y) + disc.r <= 9e-3 * (1 + 1e-9))
    cx, cy = 11e-3, 12e-3  # centre of the 22 x 24 mm field
    inside = np.hypot(assembly.x - cx, assembly.y - cy) + assembly.r <= 9e-3
    assert disc.n == int(inside.sum())


def test_cut_clusters_are_recomputed_from_what_remains(assembly, disc):
    assert disc.cluster_mass.size >= 1
    assert disc.cluster.max() == disc.cluster_mass.size - 1
    for c in range(disc.cluster_mass.size):
        m = disc.cluster == c
        mass, inertia, cx, cy = cluster_properties(disc.x[m], disc.y[m], disc.r[m], 2600.0)
        assert disc.cluster_mass[c] == pytest.approx(mass)
        assert disc.cluster_inertia[c] == pytest.approx(inertia)
        assert (disc.cluster_x[c], disc.cluster_y[c]) == pytest.approx((cx, cy))
    # at least one grain was cut: its body is lighter than the original one
    members_before = np.bincount(assembly.cluster[assembly.cluster >= 0])
    members_after = np.bincount(disc.cluster[disc.cluster >= 0])
    assert members_after.sum() < members_before.sum()


def test_rod_just_touches_the_disc(disc):
    asm, top, bottom = add_loading(disc, 18e-3, "rod")
    assert top.size == bottom.size == 1
    assert asm.r[top[0]] == pytest.approx(5 * 18e-3)
    for k in (top[0], bottom[0]):
        gap = np.hypot(disc.x - asm.x[k], disc.y - asm.y[k]) - disc.r - asm.r[k]
        assert gap.min() == pytest.approx(0.0, abs=1e-12)
    assert asm.y[top[0]] > 0 > asm.y[bottom[0]]
    assert np.all(asm.phase[[top[0], bottom[0]]] == 3)


def test_plates_have_width_d_over_six_and_touch(disc):
    asm, top, bottom = add_loading(disc, 18e-3, "plates", plate_width=3e-3,
                                   plate_sphere_radius=0.25e-3)
    width = asm.x[top].max() + 0.25e-3 - (asm.x[top].min() - 0.25e-3)
    assert width == pytest.approx(3e-3, rel=1e-9)
    assert np.all(np.diff(asm.x[top]) <= 0.5e-3 + 1e-12)  # touching spheres
    gaps = [np.min(np.hypot(disc.x - asm.x[k], disc.y - asm.y[k]) - disc.r - asm.r[k])
            for k in top]
    assert min(gaps) == pytest.approx(0.0, abs=1e-12)
    assert np.allclose(asm.y[top], asm.y[top][0])


def test_cmod_gauge_is_scaled_for_small_discs(disc):
    left, right, length = cmod_gauge(disc, 18e-3, "areas")
    assert length == pytest.approx(0.8 * 18e-3)
    scale = length / 40e-3
    assert np.all(np.abs(disc.x[left] + length / 2) <= 2.5e-3 * scale)
    assert np.all(np.abs(disc.y[right]) <= 7.5e-3 * scale)
    left_s, right_s, length_s = cmod_gauge(disc, 18e-3, "spheres")
    assert left_s.size == right_s.size == 1
    assert disc.x[right_s[0]] == pytest.approx(length_s / 2, abs=1.5e-3)


def test_specimen_file_follows_the_contract(tmp_path, assembly):
    src = write_assembly(tmp_path / "assembly.h5", assembly)
    out = tmp_path / "specimen_D18.h5"
    run_cut(src, out, 18e-3, defaults(), figure_path=tmp_path / "s.png")
    with h5py.File(out) as h5:
        assert h5.attrs["diameter_m"] == pytest.approx(18e-3)
        assert h5["loading/top"].dtype == np.int64
        assert h5["loading"].attrs["kind"] == "rod"
        assert h5["loading"].attrs["stiffness_factor"] == 10
        assert h5["cmod"].attrs["kind"] == "areas"
        assert h5["cmod"].attrs["gauge_length_m"] == pytest.approx(0.8 * 18e-3)
        top = h5["loading/top"][()]
        assert h5["particles/phase"][top[0]] == 3
    assert (tmp_path / "s.png").stat().st_size > 10_000
    back = read_assembly(out)
    assert back.n == int(h5py.File(out)["particles/x"].shape[0])


def test_yade_reference_csv_imports_with_its_loading_spheres(tmp_path):
    spec = import_csv(REFERENCE_CSV, defaults())
    assert spec.asm.n == 951
    assert spec.top.tolist() == [949] and spec.bottom.tolist() == [950]
    assert spec.asm.r[949] == spec.asm.r[950] == 0.25
    assert spec.loading_kind == "rod"
    assert spec.diameter == pytest.approx(0.050, abs=0.5e-3)
    body = spec.asm.phase != 3
    assert np.all(spec.asm.phase[body] == 1) and np.all(spec.asm.cluster == -1)
    # the disc is centred: the bounding box of its spheres is symmetric about (0, 0)
    lo = np.min(spec.asm.x[body] - spec.asm.r[body])
    hi = np.max(spec.asm.x[body] + spec.asm.r[body])
    assert lo == pytest.approx(-hi, abs=1e-9)
    run_import(REFERENCE_CSV, tmp_path / "ref.h5", defaults())
    with h5py.File(tmp_path / "ref.h5") as h5:
        assert h5["particles/r"].shape == (951,)
        assert h5.attrs["bond_tolerance"] == 0.0  # YADE bonds touching spheres only
        assert h5["loading/top"][()].tolist() == [949]


def test_import_with_clusters_and_generated_plates(tmp_path):
    rows = ["x_m,y_m,r_m,phase,cluster"]
    rng = np.random.default_rng(1)
    for k in range(40):
        a = 2 * np.pi * k / 40
        rows.append(f"{8e-3 * np.cos(a)},{8e-3 * np.sin(a)},0.5e-3,matrix,-1")
    for k, (x, y) in enumerate([(0, 0), (0.8e-3, 0), (0.4e-3, 0.6e-3)]):
        rows.append(f"{x},{y},0.5e-3,aggregate,7")
    rows.append(f"{rng.uniform(-1e-3, 1e-3)},{-4e-3},0.4e-3,matrix,-1")
    csv = tmp_path / "p.csv"
    csv.write_text("\n".join(rows) + "\n")
    spec = import_csv(csv, defaults(), loading="plates")
    assert spec.loading_kind == "plates"
    assert spec.asm.cluster_mass.size == 1
    m = spec.asm.cluster == 0
    assert m.sum() == 3
    mass, inertia, _, _ = cluster_properties(spec.asm.x[m], spec.asm.y[m], spec.asm.r[m], 2600.0)
    assert spec.asm.cluster_mass[0] == pytest.approx(mass)
    assert spec.top.size > 1
    width = np.ptp(spec.asm.x[spec.top]) + 2 * spec.asm.r[spec.top[0]]
    assert width == pytest.approx(spec.diameter / 6, rel=0.01)
