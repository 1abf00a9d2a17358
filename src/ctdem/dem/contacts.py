"""Bonds and the neighbour list: made once, rebuilt when particles may have met.

Bonds are made once before step 0 (:func:`make_bonds`) for every pair within the
bond tolerance ``|d| <= f (ri + rj)`` whose materials are both cohesive (loading
bodies are not) and that is not inside one cluster; each stores ``u0 = un`` and
starts with ``Fs = 0``.  The interaction list (:func:`rebuild`) holds every real
contact plus every candidate pair within the skin; a candidate becomes a real,
fresh, frictional contact in the step the spheres touch.  The list is updated
only when some particle has moved more than half the skin since its reference
position, so no contact can be missed: every pair not in the list lies farther
apart than ``ri + rj + skin`` at the reference positions.  The update is a full
search (:func:`rebuild`, every reference reset) or, for a few moved particles of a
large scene, a local one (:func:`add_pairs`: only their references reset, their
pairs with every other particle's reference position added), which keeps that
invariant at a cost of n per moved particle.
"""

from __future__ import annotations

import logging

import numpy as np

from ctdem.codes import BOND_ITZ, BOND_MATRIX
from ctdem.dem._kernels_contacts import (
    build_blocks,
    find_pairs,
    merge_lists,
    pair_properties,
    pairs_of,
)
from ctdem.dem.scene import MAT_AGGREGATE

__all__ = ["make_bonds", "rebuild", "add_pairs", "moved_past", "index_blocks", "properties"]

log = logging.getLogger(__name__)

# per-interaction arrays carried over a rebuild, with their fill value for new candidates
INTERACTION_FIELDS = {
    "state": (np.int8, 0), "bond": (np.int64, -1), "u0": (np.float64, 0.0),
    "kn": (np.float64, 0.0), "ks": (np.float64, 0.0), "tanphi": (np.float64, 0.0),
    "an": (np.float64, 0.0), "as_": (np.float64, 0.0), "fn": (np.float64, 0.0),
    "fsx": (np.float64, 0.0), "fsy": (np.float64, 0.0), "cnx": (np.float64, 0.0),
    "cny": (np.float64, 0.0),
}


def properties(scene, ci, cj):
    """kn, ks, an, as_, tanphi of pairs ``(ci, cj)`` under the scene's stiffness rule."""
    mt = scene.materials
    return pair_properties(ci, cj, scene.r, scene.mat, mt.rule, mt.e_mat, mt.nu_mat, mt.e_pair,
                           mt.nu_pair, mt.t_mat, mt.c_mat, mt.t_pair, mt.c_pair,
                           mt.tanphi_pair)


def make_bonds(scene, x, y, tolerance: float) -> dict:
    """The bond table of a scene at positions ``x, y``.

    Parameters
    ----------
    scene : Scene
    x, y : (N,) ndarray
        Positions at bonding time.
    tolerance : float
        Bond tolerance ``f``: pairs with ``|d| <= f (ri + rj)`` are bonded.

    Returns
    -------
    dict of ndarray
        ``i, j, kind`` (``BOND_MATRIX``, or ``BOND_ITZ``: an aggregate sphere is involved), ``u0``,
        ``kn, ks``, ``tensile_strength, shear_cohesion`` (N: ``T min(R)^2``, ``T min(R) L``
        under ``bond_capacity`` ``radius_length``, or ``T Rm^2`` with Rm the mean radius
        under ``radius_mean_squared``), ``tanphi``, ``break_step``,
        ``break_mode``.
    """
    bi, bj = find_pairs(x, y, scene.r, scene.kind, scene.cluster, float(tolerance), 0.0)
    coh = scene.materials.cohesive
    keep = coh[scene.mat[bi]] & coh[scene.mat[bj]]
    bi = np.ascontiguousarray(bi[keep])
    bj = np.ascontiguousarray(bj[keep])
    kn, ks, an, as_, tp = properties(scene, bi, bj)
    if scene.materials.bond_capacity == "radius_length":
        length_over_radius = scene.thickness_m / np.minimum(scene.r[bi], scene.r[bj])
        an = an * length_over_radius
        as_ = as_ * length_over_radius
    elif scene.materials.bond_capacity == "radius_mean_squared":
        mean_over_min = (scene.r[bi] + scene.r[bj]) / 2 / np.minimum(scene.r[bi], scene.r[bj])
        an = an * mean_over_min ** 2
        as_ = as_ * mean_over_min ** 2
    d = np.hypot(x[bj] - x[bi], y[bj] - y[bi])
    u0 = scene.r[bi] + scene.r[bj] - d
    itz = (scene.mat[bi] == MAT_AGGREGATE) | (scene.mat[bj] == MAT_AGGREGATE)
    kind = np.where(itz, BOND_ITZ, BOND_MATRIX).astype(np.uint8)
    log.info("bonds: %d (%d ITZ), tolerance %.4g", bi.size, int(np.count_nonzero(itz)),
             tolerance)
    return {"i": bi, "j": bj, "kind": kind, "u0": u0, "kn": kn, "ks": ks,
            "tensile_strength": an, "shear_cohesion": as_, "tanphi": tp,
            "break_step": np.full(bi.size, -1, np.int64),
            "break_mode": np.zeros(bi.size, np.uint8)}


def initial_interactions(scene, x, y, bonds) -> dict:
    """Interaction arrays holding the bonds as real contacts (before the first rebuild)."""
    nb = bonds["i"].size
    out = {name: np.full(nb, fill, dtype) for name, (dtype, fill) in INTERACTION_FIELDS.items()}
    out["i"] = bonds["i"].copy()
    out["j"] = bonds["j"].copy()
    out["state"][:] = 1
    out["bond"][:] = np.arange(nb)
    for name in ("u0", "kn", "ks", "tanphi"):
        out[name][:] = bonds[name]
    out["an"][:] = bonds["tensile_strength"]
    out["as_"][:] = bonds["shear_cohesion"]
    d = np.hypot(x[bonds["j"]] - x[bonds["i"]], y[bonds["j"]] - y[bonds["i"]])
    out["cnx"][:] = (x[bonds["j"]] - x[bonds["i"]]) / d
    out["cny"][:] = (y[bonds["j"]] - y[bonds["i"]]) / d
    return out


def rebuild(scene, x, y, inter: dict, skin: float) -> dict:
    """A new interaction list: the real contacts of ``inter`` plus candidates within the skin.

    Parameters
    ----------
    scene : Scene
    x, y : (N,) ndarray
        Current positions.
    inter : dict of ndarray
        The current interaction arrays (``i, j`` sorted by ``i * N + j``).
    skin : float
        Candidate pairs are those with ``|d| <= ri + rj + skin`` (m).

    Returns
    -------
    dict of ndarray
        The merged arrays (:data:`INTERACTION_FIELDS`, ``i``, ``j``), without the blocks
        (:func:`index_blocks`).
    """
    ni, nj = find_pairs(x, y, scene.r, scene.kind, scene.cluster, 1.0, float(skin))
    mi, mj, src = merge_lists(scene.n, inter["i"], inter["j"], inter["state"], ni, nj)
    return _merged(scene, inter, mi, mj, src)


def moved_past(x, y, xref, yref, skin: float) -> np.ndarray:
    """Indices of the particles more than half the skin from their reference positions."""
    return np.flatnonzero((x - xref) ** 2 + (y - yref) ** 2 > (0.5 * skin) ** 2)


def add_pairs(scene, inter: dict, moved, xref, yref, skin: float) -> dict:
    """The list with the pairs of the ``moved`` particles added (a local update).

    Parameters
    ----------
    scene : Scene
    inter : dict of ndarray
        The current interaction arrays; every row is kept as it is.
    moved : (M,) int64 ndarray
        Particles whose reference positions ``xref, yref`` were just reset to their current
        ones.
    xref, yref : (N,) ndarray
        Reference positions of every particle.
    skin : float
        The pairs added are those with ``|dref| <= ri + rj + skin`` (m).

    Returns
    -------
    dict of ndarray or None
        The merged arrays, without the blocks (:func:`index_blocks`); None when every pair
        found is in the list already (a rattler among the same neighbours: nothing to do).
    """
    ni, nj = pairs_of(np.asarray(moved, dtype=np.int64), xref, yref, scene.r, scene.kind,
                      scene.cluster, float(skin))
    keys = inter["i"] * scene.n + inter["j"]
    found = ni * scene.n + nj
    at = np.minimum(np.searchsorted(keys, found), max(keys.size - 1, 0))
    missing = keys[at] != found if keys.size else np.ones(found.size, dtype=bool)
    if not missing.any():
        return None
    keep = np.ones(inter["i"].size, dtype=inter["state"].dtype)
    mi, mj, src = merge_lists(scene.n, inter["i"], inter["j"], keep, ni[missing], nj[missing])
    return _merged(scene, inter, mi, mj, src)


def _merged(scene, inter, mi, mj, src):
    """Interaction arrays of the merged pairs ``mi, mj``: rows of ``inter`` where ``src``
    points to one, new candidates (with the stiffness they will have) elsewhere."""
    out = {"i": mi, "j": mj}
    old = src >= 0
    for name, (dtype, fill) in INTERACTION_FIELDS.items():
        arr = np.full(mi.size, fill, dtype)
        arr[old] = inter[name][src[old]]
        out[name] = arr
    new = ~old
    if np.any(new):
        kn, ks, _, _, tp = properties(scene, mi[new], mj[new])
        out["kn"][new] = kn
        out["ks"][new] = ks
        out["tanphi"][new] = tp
    # candidates keep the stiffness they will have when they touch
    cand = out["state"] == 0
    if np.any(cand & old):
        sel = cand & old
        kn, ks, _, _, tp = properties(scene, mi[sel], mj[sel])
        out["kn"][sel] = kn
        out["ks"][sel] = ks
        out["tanphi"][sel] = tp
    return out


def index_blocks(inter: dict, n: int, nchunk: int) -> None:
    """Add to ``inter`` the blocks the step kernels work on, and their crossing slots.

    Parameters
    ----------
    inter : dict of ndarray
        The interaction list (``i, j`` sorted by ``i * n + j``); gets ``p_first,
        x_start, x_k, x_slot, in_start, in_end`` (:func:`~ctdem.dem._kernels_contacts.build_blocks`)
        and the per-step outputs of the crossing interactions ``out_fx, out_fy, out_tq`` (for
        body 1) and ``in_fx, in_fy, in_tq`` (for body 2, in its incoming slots).
    n : int
        Particles.
    nchunk : int
        Blocks (fixed by the scene, never by the threads: the bits depend on it).
    """
    names = ("p_first", "x_start", "x_k", "x_slot", "in_start", "in_end")
    inter.update(zip(names, build_blocks(n, nchunk, inter["i"], inter["j"])))
    ncross = inter["x_k"].size
    for name in ("out_fx", "out_fy", "out_tq", "in_fx", "in_fy", "in_tq"):
        inter[name] = np.zeros(ncross)
