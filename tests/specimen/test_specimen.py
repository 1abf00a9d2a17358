"""Cutting discs from an assembly, loading bodies, CMOD gauge, and the CSV import."""

import h5py
import numpy as np
import pytest

from ctdem import specimen
from ctdem.config import defaults
from ctdem.formats.assembly import read_assembly, write_assembly
from ctdem.pack.clusters import cluster_properties
from ctdem.specimen.gauge import cmod_gauge
from ctdem.specimen.imported import import_csv
from ctdem.specimen.loading import add_loading
from shared_data import shared_file

REFERENCE_CSV = "reference/yade-d07-seed2/specimen.csv"  # in ../shared


def _rod():
    """The defaults with the paper's rod (the default loading is the bearing strips)."""
    cfg = defaults()
    cfg["specimen"]["loading"] = "rod"
    return cfg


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
    specimen.run(src, out, _rod(), diameter_m=18e-3, figure=tmp_path / "s.png")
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
    spec = import_csv(shared_file(REFERENCE_CSV), defaults())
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
    specimen.run_import(shared_file(REFERENCE_CSV), tmp_path / "ref.h5", defaults())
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
    # a ring with a cluster and a sphere loose inside: not one connected body, so the
    # plausibility checks are off for this test of the cluster and plate bookkeeping
    spec = import_csv(csv, defaults(), loading="plates", allow_implausible=True)
    assert spec.loading_kind == "plates"
    assert spec.asm.cluster_mass.size == 1
    m = spec.asm.cluster == 0
    assert m.sum() == 3
    mass, inertia, _, _ = cluster_properties(spec.asm.x[m], spec.asm.y[m], spec.asm.r[m], 2600.0)
    assert spec.asm.cluster_mass[0] == pytest.approx(mass)
    assert spec.top.size > 1
    width = np.ptp(spec.asm.x[spec.top]) + 2 * spec.asm.r[spec.top[0]]
    assert width == pytest.approx(spec.diameter / 6, rel=0.01)


# --- cleaning the cut, rod seats, coordination ------------------------------------------

def _lattice(nx=12, ny=10, r=0.5e-3):
    """Free spheres on a touching hexagonal lattice (x, y in m)."""
    xs, ys = [], []
    for row in range(ny):
        for col in range(nx):
            xs.append((2 * col + row % 2) * r)
            ys.append(row * np.sqrt(3) * r)
    return np.array(xs), np.array(ys)


def _assembly(x, y, r, cluster, tolerance=0.05):
    from ctdem.formats.assembly import Assembly
    cluster = np.asarray(cluster, np.int32)
    n_cl = int(cluster.max()) + 1 if (cluster >= 0).any() else 0
    table = np.array([cluster_properties(x[cluster == c], y[cluster == c], r[cluster == c],
                                         2600.0) for c in range(n_cl)]).reshape(n_cl, 4).T
    phase = np.where(cluster >= 0, 2, 1).astype(np.uint8)
    return Assembly(np.asarray(x, float), np.asarray(y, float), np.asarray(r, float), phase,
                    cluster, table[0], table[1], table[2], table[3], 2600.0, 1e-3, "union",
                    {"bond_tolerance": tolerance})


def test_clean_drops_small_fragments_hinges_and_islands():
    from ctdem.specimen.cut import clean_disc
    r = 0.5e-3
    lx, ly = _lattice()
    top = ly.max()
    n = lx.size
    # a 3-member fragment hanging on one bond above the lattice's top row (a hinge),
    # a 6-member cluster resting on two lattice spheres, a sphere on one bond, an island
    frag_x = lx[ly == top][2] + np.array([0.0, 0.5, 1.0]) * r
    frag_y = np.full(3, top + 2 * r)
    big_x = lx[ly == top][7] + r + np.arange(6) * 0.5 * r - 1.25 * r
    big_y = np.full(6, top + np.sqrt(3) * r)
    hang_x, hang_y = [lx[ly == top][10]], [top + 2 * r]
    isl_x, isl_y = [0.0, 2 * r], [top + 20 * r] * 2
    x = np.concatenate([lx, frag_x, big_x, hang_x, isl_x])
    y = np.concatenate([ly, frag_y, big_y, hang_y, isl_y])
    rr = np.full(x.size, r)
    cl = np.concatenate([np.full(n, -1), [0] * 3, [1] * 6, [-1], [-1, -1]])
    asm = _assembly(x, y, rr, cl)
    disc, stats = clean_disc(asm, min_cluster_members=5, min_bonds=2)
    assert stats == {"fragments_dropped": 1, "fragment_spheres_dropped": 3,
                     "loose_spheres_dropped": 3}
    assert disc.n == n + 6
    assert disc.cluster_mass.size == 1 and np.all(np.bincount(disc.cluster[disc.cluster >= 0]) == 6)
    # the kept cluster's body is unchanged
    assert disc.cluster_mass[0] == pytest.approx(asm.cluster_mass[1])
    # with the checks off, everything stays
    same, stats0 = clean_disc(asm, min_cluster_members=1, min_bonds=0)
    assert same.n == asm.n and stats0["loose_spheres_dropped"] == 0


def test_clean_rejects_bad_limits():
    from ctdem.errors import InputError
    from ctdem.specimen.cut import clean_disc
    lx, ly = _lattice(3, 3)
    asm = _assembly(lx, ly, np.full(lx.size, 0.5e-3), np.full(lx.size, -1))
    with pytest.raises(InputError, match="min_cluster_members"):
        clean_disc(asm, min_cluster_members=0)
    with pytest.raises(InputError, match="min_bonds"):
        clean_disc(asm, min_bonds=-1)


def test_rod_seat_removes_a_small_sphere_sticking_out(disc):
    from ctdem.specimen.cut import clean_disc
    from ctdem.specimen.loading import rod_contacts, seat_rods
    clean, _ = clean_disc(disc)
    # a small sphere on top of the pole's highest sphere: the rod would sit on it alone
    k = int(np.argmax(clean.y + clean.r))
    rs = 0.2e-3
    x = np.append(clean.x, clean.x[k])
    y = np.append(clean.y, clean.y[k] + clean.r[k] + rs)
    r = np.append(clean.r, rs)
    cl = np.append(clean.cluster, -1)
    from ctdem.formats.assembly import Assembly
    stuck = Assembly(x, y, r, np.append(clean.phase, 1).astype(np.uint8), cl.astype(np.int32),
                     clean.cluster_mass, clean.cluster_inertia, clean.cluster_x, clean.cluster_y,
                     clean.density, clean.thickness, clean.mass_rule, dict(clean.attrs))
    asm, top, _ = add_loading(stuck, 18e-3, "rod")
    gap = np.hypot(asm.x[:stuck.n] - asm.x[top[0]], asm.y[:stuck.n] - asm.y[top[0]])
    gap -= asm.r[:stuck.n] + asm.r[top[0]]
    assert int(np.argmin(gap)) == stuck.n - 1  # the rod sits on the small sphere
    seated, seat = seat_rods(stuck, 5 * 18e-3, spheres=3, max_depth=1e-3)
    assert seat["top"]["removed"] >= 1 and seat["top"]["depth_m"] > 0
    assert not np.any((seated.r == rs) & (np.hypot(seated.x - x[-1], seated.y - y[-1]) < 1e-12))
    asm2, top2, bottom2 = add_loading(seated, 18e-3, "rod")
    assert rod_contacts(asm2, top2) >= 1 and rod_contacts(asm2, bottom2) >= 1
    # spheres=1 switches the trimming off
    same, seat1 = seat_rods(stuck, 5 * 18e-3, spheres=1)
    assert same.n == stuck.n and seat1["top"]["removed"] == 0


def test_cut_run_cleans_and_records_the_rod_seats(tmp_path, assembly):
    write_assembly(tmp_path / "asm.h5", assembly)
    out = tmp_path / "spec.h5"
    spec = specimen.run(tmp_path / "asm.h5", out, _rod(), diameter_m=18e-3)
    body = spec.asm.phase != 3
    assert np.all(np.bincount(spec.asm.cluster[spec.asm.cluster >= 0]) >= 5)
    with h5py.File(out) as h5:
        assert h5.attrs["cut_fragments_dropped"] >= 0
        assert h5["loading"].attrs["top_contacts"] >= 1
        assert h5["loading"].attrs["bottom_contacts"] >= 1
        assert h5["loading"].attrs["top_seat_depth_m"] <= 1e-3 + 1e-12
    # every body has at least two bonds to the rest and all are one connected part
    from ctdem.formats.assembly import Assembly
    from ctdem.specimen.cut import connected_keep
    a = spec.asm
    only = Assembly(a.x[body], a.y[body], a.r[body], a.phase[body], a.cluster[body],
                    a.cluster_mass, a.cluster_inertia, a.cluster_x, a.cluster_y, a.density,
                    a.thickness, a.mass_rule, dict(a.attrs))
    assert connected_keep(only, a.attrs["bond_tolerance"], 2).all()


def test_coordination_counts_contacts_per_body():
    from ctdem.pack.quality import packing_report
    r = 0.5e-3
    # three free spheres in a row, touching; a 2-member cluster touching the last one
    x = np.array([0.0, 2 * r, 4 * r, 6 * r, 6.5 * r])
    y = np.zeros(5)
    asm = _assembly(x, y, np.full(5, r), [-1, -1, -1, 0, 0], tolerance=0.01)
    rep = packing_report(asm)
    # contacts between bodies: (0,1), (1,2), (2,3); members 3 and 4 share a body
    assert rep["contacts"] == 3
    assert rep["coordination"] == pytest.approx(2 * 3 / 4)  # 3 free spheres + 1 cluster
    assert rep["coordination_all"] == pytest.approx(2 * 3 / 5)
    assert rep["coordination_free"] == pytest.approx(5 / 3)  # 1 + 2 + 2 contacts


def test_solver_series_uses_the_packing_reports_coordination(tmp_path, assembly):
    from ctdem.dem.record import Recorder
    from ctdem.dem.scene import load_specimen
    from ctdem.dem.state import SimState
    from ctdem.pack.quality import packing_report
    write_assembly(tmp_path / "asm.h5", assembly)
    spec = specimen.run(tmp_path / "asm.h5", tmp_path / "spec.h5", defaults(), diameter_m=18e-3)
    scene = load_specimen(tmp_path / "spec.h5", defaults()["material"])
    state = SimState(scene, bond_tolerance=scene.bond_factor_hint, skin=1e-5)
    row = Recorder().record(state)
    a = spec.asm
    body = a.phase != 3
    from ctdem.formats.assembly import Assembly
    only = Assembly(a.x[body], a.y[body], a.r[body], a.phase[body], a.cluster[body],
                    a.cluster_mass, a.cluster_inertia, a.cluster_x, a.cluster_y, a.density,
                    a.thickness, a.mass_rule, dict(a.attrs))
    assert row["coordination"] == pytest.approx(packing_report(only)["coordination"], rel=1e-12)
    assert 4.0 < row["coordination"] < 5.5


def test_the_schema_offers_exactly_the_registered_loading_bodies():
    from ctdem.config import load_schema
    from ctdem.specimen.loading import LOADING_BODIES

    schema = load_schema()["properties"]["specimen"]["properties"]["loading"]
    assert sorted(schema["enum"]) == sorted(LOADING_BODIES)
