"""``ctdem export`` on a synthetic simulation: every file read back with meshio, checked against
the sim.h5 it came from (counts, arrays, units, the .pvd listing)."""

import json
import shutil
import xml.etree.ElementTree as ET

import h5py
import meshio
import numpy as np
import pytest

from ctdem.analysis.contacts import strong_forces
from ctdem.cli import main
from ctdem.formats.sim import load_sim
from ctdem.formats.vtk import SETS
from simfactory import make_sim

STATES = ["pre80", "peak", "post80", "end"]


@pytest.fixture(scope="module")
def exported(tmp_path_factory):
    root = tmp_path_factory.mktemp("export")
    make_sim(root / "sim.h5", D_mm=30.0)
    assert main(["export", str(root / "sim.h5"), "-o", str(root / "vtk")]) == 0
    return load_sim(root / "sim.h5"), root / "vtk"


def _read(folder, set_, state):
    return meshio.read(folder / f"{set_}_{state}.vtu")


def test_one_file_per_set_and_state_and_a_pvd_per_set_over_the_states(exported):
    sim, folder = exported
    names = sorted(p.name for p in folder.iterdir())
    assert names == sorted(["export.json", *(f"{s}.pvd" for s in SETS),
                            *(f"{s}_{t}.vtu" for s in SETS for t in STATES)])
    for set_ in SETS:
        listed = [(float(d.get("timestep")), d.get("file"))
                  for d in ET.parse(folder / f"{set_}.pvd").getroot().iter("DataSet")]
        assert listed == [(sim.snapshots[t].attrs["t"], f"{set_}_{t}.vtu") for t in STATES]
    info = json.loads((folder / "export.json").read_text())
    assert [s["step"] for s in info["states"]] == [sim.snapshots[t].attrs["step"] for t in STATES]
    assert info["parameters"] == {"force_chain_fraction": 0.5}


@pytest.mark.parametrize("state", STATES)
def test_particles_are_the_snapshot_in_metres_and_radians(exported, state):
    sim, folder = exported
    snap = sim.snapshots[state].data
    mesh = _read(folder, "particles", state)
    n = len(sim.particles["r"])
    assert mesh.points.shape == (n, 3) and mesh.cells[0].type == "vertex"
    np.testing.assert_array_equal(mesh.points[:, 0], snap["x"])
    np.testing.assert_array_equal(mesh.points[:, 1], snap["y"])
    assert np.all(mesh.points[:, 2] == 0.0)
    assert np.abs(mesh.points[:n - 2, :2]).max() < 0.5 * sim.diameter_m  # metres, not mm
    data = mesh.point_data
    np.testing.assert_array_equal(data["radius_m"], sim.particles["r"])
    np.testing.assert_array_equal(data["phase"], sim.particles["phase"])
    np.testing.assert_array_equal(data["cluster"], sim.particles["cluster"])
    np.testing.assert_array_equal(data["displacement_m"],
                                  np.column_stack([snap["ux"], snap["uy"], np.zeros(n)]))
    np.testing.assert_array_equal(data["rotation_rad"], snap["theta"])
    assert (data["phase"].dtype, data["cluster"].dtype) == (np.uint8, np.int32)


@pytest.mark.parametrize("state", STATES)
def test_bonds_carry_state_break_step_and_the_force_of_their_bonded_contact(exported, state):
    sim, folder = exported
    snap = sim.snapshots[state].data
    mesh = _read(folder, "bonds", state)
    ids = mesh.point_data["particle_id"][mesh.cells[0].data]
    np.testing.assert_array_equal(ids, np.column_stack([sim.bonds["i"], sim.bonds["j"]]))
    np.testing.assert_array_equal(mesh.points, np.column_stack(
        [snap["x"], snap["y"], np.zeros(len(snap["x"]))])[mesh.point_data["particle_id"]])
    cells = {k: v[0] for k, v in mesh.cell_data.items()}
    np.testing.assert_array_equal(cells["state"], snap["bond_state"])
    np.testing.assert_array_equal(cells["kind"], sim.bonds["kind"])
    broken = snap["bond_state"] != 0
    np.testing.assert_array_equal(cells["break_step"],
                                  np.where(broken, sim.bonds["break_step"], -1))
    assert np.all(cells["break_step"][broken] <= sim.snapshots[state].attrs["step"])
    # make_sim's contacts are the intact bonds in bond order, then two loader contacts
    intact = int((~broken).sum())
    np.testing.assert_array_equal(cells["normal_force_N"][~broken], snap["fn"][:intact])
    np.testing.assert_array_equal(cells["shear_force_N"][~broken][:, :2],
                                  np.column_stack([snap["fs_x"], snap["fs_y"]])[:intact])
    assert np.all(cells["normal_force_N"][broken] == 0.0)


@pytest.mark.parametrize("state", STATES)
def test_the_crack_is_the_bonds_broken_by_then(exported, state):
    sim, folder = exported
    snap = sim.snapshots[state].data
    broken = np.flatnonzero(snap["bond_state"] != 0)
    info = json.loads((folder / "export.json").read_text())
    counts = {s["state"]: s["counts"] for s in info["states"]}[state]
    assert counts["crack"]["cells"] == broken.size
    if broken.size == 0:
        return
    mesh = _read(folder, "crack", state)
    ids = mesh.point_data["particle_id"][mesh.cells[0].data]
    np.testing.assert_array_equal(ids, np.column_stack([sim.bonds["i"], sim.bonds["j"]])[broken])
    np.testing.assert_array_equal(mesh.cell_data["mode"][0], snap["bond_state"][broken])
    assert set(mesh.cell_data["mode"][0]) <= {1, 2}
    np.testing.assert_array_equal(mesh.cell_data["break_step"][0],
                                  sim.bonds["break_step"][broken])


def test_the_crack_grows_from_peak_to_end(exported):
    _, folder = exported
    cells = [len(_read(folder, "crack", t).cells[0].data) for t in ("peak", "post80", "end")]
    assert 0 < cells[0] <= cells[1] <= cells[2]


@pytest.mark.parametrize("state", STATES)
def test_force_chains_are_the_strong_compressive_contacts_of_the_analysis(exported, state):
    sim, folder = exported
    snap = sim.snapshots[state].data
    mesh = _read(folder, "force_chains", state)
    fn = mesh.cell_data["normal_force_N"][0]
    info = {s["state"]: s for s in json.loads((folder / "export.json").read_text())["states"]}
    threshold = info[state]["force_chain_threshold_N"]
    phase = sim.particles["phase"]
    specimen = (phase[snap["contact_i"]] != 3) & (phase[snap["contact_j"]] != 3)
    assert threshold == pytest.approx(0.5 * snap["fn"][specimen].max())
    assert np.all(fn > threshold)
    assert np.all(phase[mesh.point_data["particle_id"]] != 3)  # loader contacts left out
    share = strong_forces(snap["fn"], snap["contact_i"], snap["contact_j"], phase)
    compressive = int(np.sum(specimen & (snap["fn"] > 0)))
    assert len(fn) == round(share["strong_compressive_share"] * compressive)
    assert mesh.cell_data["bonded"][0].dtype == np.uint8


def test_the_force_chain_fraction_is_an_option(exported, tmp_path):
    sim, folder = exported
    assert main(["export", str(sim.path), "-o", str(tmp_path / "vtk"),
                 "--force-chain-fraction", "0.2"]) == 0
    loose = len(_read(tmp_path / "vtk", "force_chains", "peak").cells[0].data)
    strict = len(_read(folder, "force_chains", "peak").cells[0].data)
    assert loose > strict
    info = json.loads((tmp_path / "vtk" / "export.json").read_text())
    assert info["parameters"] == {"force_chain_fraction": 0.2}


def test_a_snapshot_whose_arrays_disagree_is_refused_in_one_line(exported, tmp_path, capsys):
    sim, _ = exported
    bad = tmp_path / "sim.h5"
    shutil.copy(sim.path, bad)
    with h5py.File(bad, "a") as h5:
        fs_x = h5["snapshots/peak/fs_x"][()]
        del h5["snapshots/peak/fs_x"]
        h5["snapshots/peak/fs_x"] = fs_x[:-1]
    assert main(["export", str(bad), "-o", str(tmp_path / "vtk")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"ctdem export: error: {bad}: /snapshots/peak/fs_x: {fs_x.size - 1} values "
                   f"for {fs_x.size} contacts; regenerate sim.h5 with `ctdem simulate`"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sim.h5"]
