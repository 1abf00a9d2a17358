"""``ctdem export``: the snapshots of a ``sim.h5`` as VTK files for ParaView (ctdem.formats.vtk).

Every snapshot state the file holds (pre80, peak, post80, end), in the order of its steps,
becomes one frame of four sets (docs/file-formats.md, "VTK export"):

* ``particles``: every sphere (loading bodies too) at its position in that state, with its
  radius, phase, cluster, displacement since the start and rotation.  sim.h5 keeps no
  velocities, so none are exported.
* ``bonds``: every bond of ``/bonds`` as a line between its spheres, with its state in that
  snapshot (0 intact, 1 broken in tension, 2 in shear), kind, the step it broke (-1 while
  intact) and the normal and shear force of the bonded contact that carries it (0 once broken:
  what the broken pair may still carry by friction is a contact, not a bond).
* ``crack``: the bonds broken by that state, with their mode, kind and break step.
* ``force_chains``: the contacts whose compressive normal force exceeds ``fraction`` times the
  largest one, loading-body contacts left out, as the analysis counts strong forces
  (:func:`ctdem.analysis.contacts.strong_compressive`, ``analysis.strong_force_fraction``).

The line sets carry only the spheres their lines touch, each with its ``particle_id`` (its
index in ``/particles``).
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np

from ctdem.analysis.contacts import strong_compressive
from ctdem.errors import InputError
from ctdem.formats.outputs import claim_outputs
from ctdem.formats.sim import SNAPSHOT_STATES, Sim, load_sim
from ctdem.formats.vtk import Frame, Piece, check_target, write_vtk

__all__ = ["run", "frames"]

log = logging.getLogger(__name__)

#: The arrays a snapshot must hold for contacts; the optional ones that go with them.
_CONTACTS = {"contact_i", "contact_j", "fn"}
_CONTACT_EXTRAS = ("fs_x", "fs_y", "contact_bonded")



def _lines(xyz, i, j, cell_data) -> Piece:
    """A line set between spheres ``i`` and ``j``, keeping only the spheres it touches."""
    ends = np.concatenate([i, j]).astype(np.int64)
    used, inverse = np.unique(ends, return_inverse=True)
    cells = inverse.reshape(2, -1).T
    return Piece(xyz[used], cells, {"particle_id": used}, cell_data)


def _vector(fx, fy):
    return np.column_stack([fx, fy, np.zeros_like(fx)])


def _pair_key(i, j, n):
    i, j = np.asarray(i, dtype=np.int64), np.asarray(j, dtype=np.int64)
    return np.minimum(i, j) * n + np.maximum(i, j)


def _bond_forces(sim: Sim, data: dict, intact: np.ndarray, n: int) -> dict:
    """Normal and shear force of each intact bond from the bonded contact on its pair (0 for a
    broken bond, and where no contact holds it)."""
    if not _CONTACTS <= set(data):
        return {}
    bonded = np.asarray(data.get("contact_bonded", np.ones(len(data["fn"]), bool)), bool)
    keys = _pair_key(data["contact_i"], data["contact_j"], n)[bonded]
    order = np.argsort(keys, kind="stable")
    keys = keys[order]
    bond_keys = _pair_key(sim.bonds["i"], sim.bonds["j"], n)
    found = np.zeros(bond_keys.size, dtype=bool)
    source = np.zeros(bond_keys.size, dtype=np.int64)
    if keys.size:
        at = np.minimum(np.searchsorted(keys, bond_keys), keys.size - 1)
        found = (keys[at] == bond_keys) & intact
        source = np.flatnonzero(bonded)[order][at]

    def gather(values):
        out = np.zeros(bond_keys.size)
        out[found] = np.asarray(values, dtype=float)[source[found]]
        return out

    out = {"normal_force_N": gather(data["fn"])}
    if {"fs_x", "fs_y"} <= set(data):
        out["shear_force_N"] = _vector(gather(data["fs_x"]), gather(data["fs_y"]))
    return out


def _require(sim: Sim, state: str, data: dict, names, length: int, what: str):
    for name in names:
        if name not in data:
            raise InputError(sim.path, f"/snapshots/{state}/{name}", "dataset missing",
                             "regenerate sim.h5 with `ctdem simulate`")
        if len(data[name]) != length:
            raise InputError(sim.path, f"/snapshots/{state}/{name}",
                             f"{len(data[name])} values for {length} {what}",
                             "regenerate sim.h5 with `ctdem simulate`")


def _frame(sim: Sim, state: str, fraction: float) -> Frame:
    snapshot = sim.snapshots[state]
    data = snapshot.data
    n = len(sim.particles["r"])
    _require(sim, state, data, ("x", "y"), n, "particles")
    xyz = np.column_stack([data["x"], data["y"], np.zeros(n)])
    point_data = {"radius_m": sim.particles["r"], "phase": sim.particles["phase"],
                  "cluster": sim.particles["cluster"]}
    if {"ux", "uy"} <= set(data):
        _require(sim, state, data, ("ux", "uy"), n, "particles")
        point_data["displacement_m"] = _vector(data["ux"], data["uy"])
    if "theta" in data:
        _require(sim, state, data, ("theta",), n, "particles")
        point_data["rotation_rad"] = data["theta"]
    pieces = {"particles": Piece(xyz, np.arange(n).reshape(-1, 1), point_data, {})}
    if _CONTACTS <= set(data):
        _require(sim, state, data, ["contact_i", "contact_j",
                                    *(k for k in _CONTACT_EXTRAS if k in data)],
                 len(data["fn"]), "contacts")
    if sim.bonds and "bond_state" in data:
        nb = len(sim.bonds["i"])
        _require(sim, state, data, ("bond_state",), nb, "bonds")
        bond_state = np.asarray(data["bond_state"])
        broken = bond_state != 0
        break_step = np.where(broken, sim.bonds["break_step"], -1)
        pieces["bonds"] = _lines(xyz, sim.bonds["i"], sim.bonds["j"], {
            "state": bond_state, "kind": sim.bonds["kind"], "break_step": break_step,
            **_bond_forces(sim, data, ~broken, n)})
        pieces["crack"] = _lines(xyz, sim.bonds["i"][broken], sim.bonds["j"][broken], {
            "mode": bond_state[broken], "kind": sim.bonds["kind"][broken],
            "break_step": break_step[broken]})
    threshold = np.nan
    if _CONTACTS <= set(data):
        strong, threshold = strong_compressive(data["fn"], data["contact_i"], data["contact_j"],
                                               sim.particles["phase"], fraction=fraction)
        chains = {"normal_force_N": np.asarray(data["fn"])[strong]}
        if {"fs_x", "fs_y"} <= set(data):
            chains["shear_force_N"] = _vector(np.asarray(data["fs_x"])[strong],
                                              np.asarray(data["fs_y"])[strong])
        if "contact_bonded" in data:
            chains["bonded"] = np.asarray(data["contact_bonded"])[strong]
        pieces["force_chains"] = _lines(xyz, np.asarray(data["contact_i"])[strong],
                                        np.asarray(data["contact_j"])[strong], chains)
    return Frame(state, snapshot.attrs, threshold, pieces)


def frames(sim: Sim, fraction: float) -> list:
    """The frames of every snapshot, in the order of their steps.

    Parameters
    ----------
    sim : Sim
        A simulation with snapshots (:func:`ctdem.formats.sim.load_sim`).
    fraction : float
        Force-chain threshold as a fraction of the largest compressive contact force.

    Returns
    -------
    list of Frame

    Raises
    ------
    InputError
        If the file has no snapshots, a snapshot lacks its positions, its step or time, an
        array's length does not match the particles, bonds or contacts it belongs to, or
        the snapshots do not all hold the same sets.
    """
    if not sim.snapshots:
        raise InputError(sim.path, "/snapshots", "no snapshots",
                         "rerun `ctdem simulate`: it records pre80, peak, post80 and end")
    for state, snapshot in sim.snapshots.items():
        for key in ("step", "t"):
            if key not in snapshot.attrs:
                raise InputError(sim.path, f"/snapshots/{state}", f"attribute {key} missing",
                                 "regenerate sim.h5 with `ctdem simulate`")
    rank = {name: k for k, name in enumerate(SNAPSHOT_STATES)}
    states = sorted(sim.snapshots, key=lambda s: (int(sim.snapshots[s].attrs["step"]),
                                                  rank.get(s, len(rank)), s))
    out = [_frame(sim, state, fraction) for state in states]
    sets = {f.state: sorted(f.pieces) for f in out}
    if len({tuple(v) for v in sets.values()}) > 1:
        raise InputError(sim.path, "/snapshots", f"the snapshots hold different sets {sets}",
                         "regenerate sim.h5 with `ctdem simulate`")
    return out


def run(sim_path, out_dir, config, *, force_chain_fraction=None) -> Path:
    """Export a simulation's snapshots to a folder of VTK files (``ctdem export``).

    Parameters
    ----------
    sim_path : path-like
        A ``sim.h5`` written by ``ctdem simulate``.
    out_dir : path-like
        The output folder: new, empty, or an earlier export (replaced whole, atomically).
    config : mapping
        The validated configuration; ``analysis.strong_force_fraction`` is the default
        force-chain threshold.
    force_chain_fraction : float, optional
        Overrides it (0 < f < 1).

    Returns
    -------
    pathlib.Path
        ``out_dir``.

    Raises
    ------
    InputError
        If the input is not a sim file with snapshots, the fraction is out of range, or the
        output folder holds anything but an earlier export; nothing is written then.
    """
    fraction = config["analysis"]["strong_force_fraction"] if force_chain_fraction is None \
        else float(force_chain_fraction)
    if not 0.0 < fraction < 1.0:
        raise InputError(None, "--force-chain-fraction", f"must be in (0, 1), got {fraction!r}",
                         "give a fraction of the largest compressive force, e.g. 0.5")
    claim_outputs([sim_path], {}, {"-o": out_dir})
    out_dir = check_target(out_dir)
    sim = load_sim(sim_path)
    exported = frames(sim, fraction)
    write_vtk(out_dir, exported, inputs=[sim_path],
              parameters={"force_chain_fraction": fraction})
    log.info("%s: %d states (%s) of %d particles -> %s", sim_path, len(exported),
             ", ".join(f.state for f in exported), len(sim.particles["r"]), out_dir)
    return out_dir
