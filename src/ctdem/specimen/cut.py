"""Cutting a disc from an assembly and cleaning what the cut leaves loose."""

from __future__ import annotations

import logging

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ctdem.errors import InputError
from ctdem.formats.assembly import Assembly
from ctdem.pack.clusters import cluster_properties
from ctdem.pack.quality import contacts

__all__ = ["subset_assembly", "field_of", "rotate_assembly", "cut_disc", "body_graph",
           "connected_keep", "clean_disc"]


log = logging.getLogger(__name__)


def subset_assembly(asm: Assembly, keep, shift=(0.0, 0.0)) -> Assembly:
    """The spheres ``keep`` of an assembly, clusters renumbered and their bodies recomputed.

    Parameters
    ----------
    asm : Assembly
    keep : (N,) bool ndarray or index array
        The spheres kept, in their order.
    shift : (float, float)
        Subtracted from the centres (m): the new origin.
    """
    x = asm.x[keep] - shift[0]
    y = asm.y[keep] - shift[1]
    r = asm.r[keep]
    cl = asm.cluster[keep]
    old = np.unique(cl[cl >= 0])
    new_cl = np.full(cl.shape, -1, np.int32)
    new_cl[cl >= 0] = np.searchsorted(old, cl[cl >= 0]).astype(np.int32)
    table = np.zeros((4, old.size))
    for c in range(old.size):
        m = new_cl == c
        table[:, c] = cluster_properties(x[m], y[m], r[m], asm.density, asm.mass_rule)
    return Assembly(x, y, r, asm.phase[keep], new_cl, table[0], table[1], table[2], table[3],
                    asm.density, asm.thickness, asm.mass_rule, dict(asm.attrs))


def field_of(asm: Assembly):
    """The packed field [x0, y0, x1, y1] (m): ``field_m``, else the spheres' bounding box."""
    return np.asarray(asm.attrs.get("field_m", [asm.x.min() - asm.r.max(),
                                                asm.y.min() - asm.r.max(),
                                                asm.x.max() + asm.r.max(),
                                                asm.y.max() + asm.r.max()]), float)


def rotate_assembly(asm: Assembly, angle, center=(0.0, 0.0)) -> Assembly:
    """The assembly turned counter-clockwise by ``angle`` (rad) about ``center`` (m).

    Sphere and cluster centres turn; masses and inertias (about z through the centroid) do
    not change.  A graded band (a strip in x) would no longer be one, so it is refused.

    Raises
    ------
    InputError
        For an assembly with a graded band (``graded_band_center_x_m``).
    """
    if "graded_band_center_x_m" in asm.attrs:
        raise InputError(None, "--angle-deg", "a graded-resolution assembly cannot be turned: "
                         "its fine band would no longer be vertical",
                         "give angle 0, or pack without pack.graded.band_width_mm")
    c, s = np.cos(angle), np.sin(angle)
    cx, cy = float(center[0]), float(center[1])

    def turn(x, y):
        return cx + c * (x - cx) - s * (y - cy), cy + s * (x - cx) + c * (y - cy)

    x, y = turn(asm.x, asm.y)
    cl_x, cl_y = turn(asm.cluster_x, asm.cluster_y)
    return Assembly(x, y, asm.r.copy(), asm.phase.copy(), asm.cluster.copy(),
                    asm.cluster_mass.copy(), asm.cluster_inertia.copy(), cl_x, cl_y,
                    asm.density, asm.thickness, asm.mass_rule, dict(asm.attrs))


def cut_disc(asm: Assembly, diameter, center=None, source="assembly.h5",
             angle=0.0) -> Assembly:
    """Cut a disc of ``diameter`` m centred at ``center`` (m; default the field's centre).

    ``angle`` (rad) turns the loading axis through the slice: the disc is cut at the same
    place and then turned clockwise by ``angle`` about its centre, so that the diameter at
    ``angle`` counter-clockwise from the slice's vertical becomes the specimen's vertical,
    the loading axis.  This equals cutting the assembly turned by ``-angle`` about the
    centre (tests/specimen); ``angle`` 0 turns nothing.

    Raises
    ------
    InputError
        When the disc does not fit in the assembly's field, or ``angle`` is not 0 for a
        graded-resolution assembly.
    """
    field = field_of(asm)
    width, height = field[2] - field[0], field[3] - field[1]
    if center is None:
        center = ((field[0] + field[2]) / 2, (field[1] + field[3]) / 2)
    cx, cy = float(center[0]), float(center[1])
    R = diameter / 2
    slack = 1e-9 + 1e-6 * diameter
    if (diameter > min(width, height) + slack or cx - R < field[0] - slack
            or cx + R > field[2] + slack or cy - R < field[1] - slack
            or cy + R > field[3] + slack):
        raise InputError(source, "--diameter-mm",
                         f"a {diameter * 1e3:g} mm disc at ({cx * 1e3:g}, {cy * 1e3:g}) mm does "
                         f"not fit the {width * 1e3:g} x {height * 1e3:g} mm field",
                         f"give a diameter of at most {min(width, height) * 1e3:g} mm or move "
                         "--center-mm")
    d_max = float(asm.attrs.get("d_max_m", 2 * asm.r.max()))
    if diameter < 3 * d_max:
        log.warning("%s: disc of %.3g mm is below 3 d_max = %.3g mm; the specimen is hardly "
                    "a continuum", source, diameter * 1e3, 3 * d_max * 1e3)
    keep = np.hypot(asm.x - cx, asm.y - cy) + asm.r <= R * (1 + 1e-12)
    if not keep.any():
        raise InputError(source, "--diameter-mm", "the disc holds no sphere",
                         "give a larger diameter")
    disc = subset_assembly(asm, keep, (cx, cy))
    if angle:
        disc = rotate_assembly(disc, -angle)
    if "graded_band_center_x_m" in disc.attrs:
        # the band centre moves with the disc to the specimen's coordinates
        disc.attrs["graded_band_center_x_m"] = float(disc.attrs["graded_band_center_x_m"]) - cx
    return disc


def body_graph(asm: Assembly, tolerance):
    """Bonds between bodies (free spheres and clusters) of the specimen's spheres.

    Returns
    -------
    node : (N,) int64 ndarray
        Body of each sphere: the sphere's own id when free, ``N + cluster`` for a member.
    ni, nj : (B,) int64 ndarray
        Bodies of each pair within ``(1 + tolerance)(r_i + r_j)`` that is not inside one
        cluster (the pairs the solver bonds).
    i, j : (B,) int64 ndarray
        The spheres of those pairs.
    """
    n = asm.n
    i, j, _ = contacts(asm.x, asm.y, asm.r, 1.0 + tolerance)
    same = (asm.cluster[i] >= 0) & (asm.cluster[i] == asm.cluster[j])
    i, j = i[~same], j[~same]
    node = np.where(asm.cluster >= 0, n + asm.cluster.astype(np.int64), np.arange(n))
    return node, node[i], node[j], i, j


def connected_keep(asm: Assembly, tolerance, min_bonds):
    """Spheres of the main body: the largest connected part once weakly held bodies go.

    A body (free sphere or rigid cluster) with fewer than ``min_bonds`` bonds to the rest
    is a hinge or a loose particle (bonds carry no moment); it is removed, and removal is
    repeated until every body left has ``min_bonds`` bonds; of what remains, the connected
    part with the most spheres is kept.
    """
    n = asm.n
    if n == 0:
        return np.zeros(0, bool)
    node, ni, nj, _, _ = body_graph(asm, tolerance)
    n_nodes = n + int(asm.cluster_mass.size)
    alive = np.zeros(n_nodes, bool)
    alive[node] = True
    while True:
        live = alive[ni] & alive[nj]
        deg = (np.bincount(ni[live], minlength=n_nodes)
               + np.bincount(nj[live], minlength=n_nodes))
        weak = alive & (deg < min_bonds)
        if not weak.any():
            break
        alive &= ~weak
    if not alive.any():
        return np.zeros(n, bool)
    live = alive[ni] & alive[nj]
    graph = coo_matrix((np.ones(int(live.sum())), (ni[live], nj[live])),
                       shape=(n_nodes, n_nodes))
    _, label = connected_components(graph, directed=False)
    sizes = np.bincount(label[node][alive[node]], minlength=label.max() + 1)
    return alive[node] & (label[node] == int(np.argmax(sizes)))


def clean_disc(asm: Assembly, min_cluster_members=5, min_bonds=2, tolerance=None):
    """Remove what a cut leaves loose: small cluster fragments, weakly held and isolated parts.

    Parameters
    ----------
    asm : Assembly
        A cut disc (no loading bodies).
    min_cluster_members : int
        A cluster the cut left with fewer members is dropped with its members (not turned
        into free spheres: its members overlap by up to half their diameter, which as
        matrix spheres would make a stiff, strongly bonded knot; a fragment this small is
        below the segment's smallest aggregate and lies at the disc's edge, so dropping it
        only notches the outline).  1 keeps every fragment.
    min_bonds : int
        Bodies (free spheres, clusters) with fewer bonds to the rest are removed,
        repeatedly (see :func:`connected_keep`); then only the largest connected part
        is kept.  Bonds are the pairs within the bond tolerance outside one cluster, the
        pairs the solver bonds.  0 keeps everything connected or not.
    tolerance : float, optional
        Bond tolerance (default the assembly's ``bond_tolerance`` attribute, else 0).

    Returns
    -------
    disc : Assembly
        The cleaned disc, clusters renumbered and their bodies recomputed.
    stats : dict
        ``fragments_dropped``, ``fragment_spheres_dropped``, ``loose_spheres_dropped``.

    Raises
    ------
    InputError
        ``min_cluster_members`` < 1 or ``min_bonds`` < 0.
    """
    if int(min_cluster_members) < 1:
        raise InputError(None, "specimen.min_cluster_members",
                         f"must be >= 1, got {min_cluster_members}", "give 1 to keep all")
    if int(min_bonds) < 0:
        raise InputError(None, "specimen.min_bonds", f"must be >= 0, got {min_bonds}",
                         "give 0 to keep every particle")
    if tolerance is None:
        tolerance = float(asm.attrs.get("bond_tolerance", 0.0))
    members = np.bincount(asm.cluster[asm.cluster >= 0], minlength=asm.cluster_mass.size)
    small = np.flatnonzero(members < int(min_cluster_members))
    keep = ~np.isin(asm.cluster, small)
    stats = {"fragments_dropped": int(small.size),
             "fragment_spheres_dropped": int((~keep).sum())}
    disc = subset_assembly(asm, keep) if small.size else asm
    if min_bonds > 0 and disc.n:
        keep = connected_keep(disc, tolerance, int(min_bonds))
        stats["loose_spheres_dropped"] = int((~keep).sum())
        if not keep.all():
            disc = subset_assembly(disc, keep)
    else:
        stats["loose_spheres_dropped"] = 0
    return disc, stats
