"""Stage 3, cut and import: a disc specimen with its loading bodies and CMOD gauge.

``cut``: a disc of diameter D is cut from an assembly (through the aggregate clusters, as
the paper cut 50 mm from 150 mm): spheres that are not wholly inside are dropped, each
cluster keeps what remains as one rigid body with its mass and inertia recomputed.
The disc is moved to centre (0, 0).  Then :func:`clean_disc` drops what the cut leaves
loose: cluster fragments of fewer than ``min_cluster_members`` members (dropped, not made
free spheres), bodies held by fewer than ``min_bonds`` bonds (hinges), and every part not
connected to the main body; with rod loading :func:`seat_rods` trims each pole so that
the rod sits on a firm sphere and bears on a few spheres after little travel.

Loading bodies (phase 3, never overlapping the disc: each is placed just touching it):
``rod``, one large stiff sphere at the top and at the bottom (paper Sect. 4); ``plates``,
a row of touching stiff spheres of width b = D/6 (Sect. 8).  The CMOD gauge is two groups of
particles: ``areas`` (two 5 x 15 mm areas 40 mm apart at mid-height) or ``spheres`` (two
spheres 65 mm apart), scaled down where D is too small.

``import``: the same specimen file from a CSV of ``x_m, y_m, r_m[, phase, cluster]``.
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ctdem import io
from ctdem.clusters import cluster_properties
from ctdem.errors import InputError
from ctdem.pack import (PHASE_AGGREGATE, PHASE_LOAD, PHASE_MATRIX, Assembly, assembly_attrs,
                        assembly_datasets, contacts, read_assembly)

__all__ = ["Specimen", "cut_disc", "clean_disc", "seat_rods", "rod_contacts", "add_loading",
           "cmod_gauge", "import_csv", "write_specimen", "run_cut", "run_import"]

log = logging.getLogger(__name__)

CSV_PHASES = {"matrix": PHASE_MATRIX, "aggregate": PHASE_AGGREGATE, "load_top": PHASE_LOAD,
              "load_bottom": PHASE_LOAD}


class Specimen:
    """A disc specimen: an :class:`Assembly` centred at (0, 0) plus loading and gauge ids."""

    def __init__(self, asm: Assembly, diameter, top, bottom, loading_kind, stiffness_factor,
                 cmod_left, cmod_right, cmod_kind, gauge_length):
        self.asm = asm
        self.diameter = float(diameter)
        self.top = np.asarray(top, np.int64)
        self.bottom = np.asarray(bottom, np.int64)
        self.loading_kind = loading_kind
        self.stiffness_factor = float(stiffness_factor)
        self.cmod_left = np.asarray(cmod_left, np.int64)
        self.cmod_right = np.asarray(cmod_right, np.int64)
        self.cmod_kind = cmod_kind
        self.gauge_length = float(gauge_length)
        self.cut_report = None  # what ctdem cut removed and how the rods sit (run_cut)


def _subset(asm: Assembly, keep, shift=(0.0, 0.0)) -> Assembly:
    """The spheres ``keep`` of an assembly, clusters renumbered and their bodies recomputed."""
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


def cut_disc(asm: Assembly, diameter, center=None, source="assembly.h5") -> Assembly:
    """Cut a disc of ``diameter`` m centred at ``center`` (m; default the field's centre).

    Raises
    ------
    InputError
        When the disc does not fit in the assembly's field.
    """
    field = np.asarray(asm.attrs.get("field_m", [asm.x.min() - asm.r.max(),
                                                 asm.y.min() - asm.r.max(),
                                                 asm.x.max() + asm.r.max(),
                                                 asm.y.max() + asm.r.max()]), float)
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
    disc = _subset(asm, keep, (cx, cy))
    if "graded_band_center_x_m" in disc.attrs:
        # the band centre moves with the disc to the specimen's coordinates
        disc.attrs["graded_band_center_x_m"] = float(disc.attrs["graded_band_center_x_m"]) - cx
    return disc


def _body_graph(asm: Assembly, tolerance):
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


def _connected_keep(asm: Assembly, tolerance, min_bonds):
    """Spheres of the main body: the largest connected part once weakly held bodies go.

    A body (free sphere or rigid cluster) with fewer than ``min_bonds`` bonds to the rest
    is a hinge or a loose particle (bonds carry no moment); it is removed, and removal is
    repeated until every body left has ``min_bonds`` bonds; of what remains, the connected
    part with the most spheres is kept.
    """
    n = asm.n
    if n == 0:
        return np.zeros(0, bool)
    node, ni, nj, _, _ = _body_graph(asm, tolerance)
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
        repeatedly (see :func:`_connected_keep`); then only the largest connected part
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
    disc = _subset(asm, keep) if small.size else asm
    if min_bonds > 0 and disc.n:
        keep = _connected_keep(disc, tolerance, int(min_bonds))
        stats["loose_spheres_dropped"] = int((~keep).sum())
        if not keep.all():
            disc = _subset(disc, keep)
    else:
        stats["loose_spheres_dropped"] = 0
    return disc, stats


def _touching_height(x, y, r, xs, rs, top=True):
    """Height of a row of spheres (centres xs, radii rs) that just touches the disc."""
    best = -np.inf
    sign = 1.0 if top else -1.0
    for xk, rk in zip(xs, rs):
        reach = r + rk
        dx = x - xk
        near = np.abs(dx) < reach
        if near.any():
            h = sign * y[near] + np.sqrt(reach[near] ** 2 - dx[near] ** 2)
            best = max(best, float(h.max()))
    return sign * best


def add_loading(asm: Assembly, diameter, kind="rod", rod_radius=None, plate_width=None,
                plate_sphere_radius=0.5e-3):
    """Append the loading bodies, each placed so that it just touches the disc.

    Returns
    -------
    asm : Assembly
        With the loading spheres appended (phase 3, cluster -1).
    top, bottom : (K,) int64 ndarray
        Their particle ids.
    """
    if kind == "rod":
        rk = np.array([rod_radius if rod_radius else 5.0 * diameter])
        xs = np.zeros(1)
    elif kind == "plates":
        b = plate_width if plate_width else diameter / 6
        rp = plate_sphere_radius
        count = max(int(np.ceil((b - 2 * rp) / (2 * rp))) + 1, 1)
        xs = np.linspace(-b / 2 + rp, b / 2 - rp, count) if count > 1 else np.zeros(1)
        rk = np.full(xs.size, rp)
    else:
        raise ValueError(f"unknown loading kind {kind!r}")
    y_top = _touching_height(asm.x, asm.y, asm.r, xs, rk, top=True)
    y_bot = _touching_height(asm.x, asm.y, asm.r, xs, rk, top=False)
    n = asm.n
    k = xs.size
    out = Assembly(np.concatenate([asm.x, xs, xs]),
                   np.concatenate([asm.y, np.full(k, y_top), np.full(k, y_bot)]),
                   np.concatenate([asm.r, rk, rk]),
                   np.concatenate([asm.phase, np.full(2 * k, PHASE_LOAD, np.uint8)]),
                   np.concatenate([asm.cluster, np.full(2 * k, -1, np.int32)]),
                   asm.cluster_mass, asm.cluster_inertia, asm.cluster_x, asm.cluster_y,
                   asm.density, asm.thickness, asm.mass_rule, dict(asm.attrs))
    return out, np.arange(n, n + k), np.arange(n + k, n + 2 * k)


def rod_contacts(asm: Assembly, loaders, gap=1e-9):
    """Specimen spheres within ``gap`` (m) of any of the loading spheres ``loaders``."""
    body = np.flatnonzero(asm.phase != PHASE_LOAD)
    near = np.zeros(body.size, bool)
    for k in np.atleast_1d(loaders):
        g = (np.hypot(asm.x[body] - asm.x[k], asm.y[body] - asm.y[k]) - asm.r[body]
             - asm.r[k])
        near |= g <= gap
    return int(np.count_nonzero(near))


def _rod_gaps(asm: Assembly, rod_radius, top=True):
    """Gaps (m) of every sphere to a rod of ``rod_radius`` on the centre line touching the disc."""
    y_rod = _touching_height(asm.x, asm.y, asm.r, np.zeros(1), np.array([rod_radius]), top)
    return np.hypot(asm.x, asm.y - y_rod) - asm.r - rod_radius, y_rod


def seat_rods(asm: Assembly, rod_radius, spheres=3, gap=20e-6, max_depth=1e-3,
              half_width=None, min_cluster_members=5, min_bonds=2, min_seat_bonds=3,
              tolerance=None):
    """Trim the poles of a disc so that each rod sits on a firm seat of several spheres.

    A rod placed just touching a rough disc touches one sphere, often a small one sticking
    out on two bonds, and the next spheres lie 0.05-0.4 mm away: the load would go through
    that sphere until it is crushed into the disc.  At each pole the sphere the rod touches
    is removed, repeatedly (each time followed by :func:`clean_disc`), and of the states
    met while the rod sinks by at most ``max_depth`` the one is kept where the rod touches a
    firm sphere (a cluster member, or a free sphere with ``min_seat_bonds`` bonds and a
    radius of at least the median free radius: a small sphere's bonds, T min(R)^2, are the
    weakest of the disc) within
    ``half_width`` of the centre line and bears on ``spheres`` spheres within that width
    after the least travel counted from the untrimmed pole (depth trimmed plus the gap of
    the ``spheres``-th nearest sphere); the search stops when that is at most ``gap``.
    The untrimmed disc is kept when it is firm and no trimmed state is better.

    Parameters
    ----------
    asm : Assembly
        A cleaned disc without loading bodies.
    rod_radius : float
        m.
    spheres : int
        Spheres the seat should hold; 1 or less returns the disc unchanged.
    gap, max_depth : float
        m, as above.
    half_width : float, optional
        m; default D/12 (half the paper's plate width b = D/6), D from the spheres.
    min_cluster_members, min_bonds, tolerance
        Passed to :func:`clean_disc`.
    min_seat_bonds : int
        Bonds a free sphere needs to be a seat.

    Returns
    -------
    disc : Assembly
    seat : dict
        Per pole (``top``, ``bottom``): ``removed`` spheres, ``depth_m`` (how far the rod
        sank), ``travel_m`` (gap of the ``spheres``-th nearest sphere), ``touching``
        (spheres within ``gap`` of the rod).
    """
    if tolerance is None:
        tolerance = float(asm.attrs.get("bond_tolerance", 0.0))
    if half_width is None:
        half_width = float(np.max(np.hypot(asm.x, asm.y) + asm.r)) / 6
    free = asm.cluster < 0
    r_median = float(np.median(asm.r[free])) if free.any() else 0.0
    seat = {}
    for pole, top in (("top", True), ("bottom", False)):
        def score(state):
            g, y_rod = _rod_gaps(state, rod_radius, top)
            k = int(np.argmin(g))
            if state.cluster[k] >= 0:
                firm = True
            else:
                _, _, _, i, j = _body_graph(state, tolerance)
                firm = (int(np.count_nonzero(i == k) + np.count_nonzero(j == k)) >= min_seat_bonds
                        and state.r[k] >= r_median)
            firm = firm and abs(state.x[k]) <= half_width
            near = np.sort(g[np.abs(state.x) <= half_width])
            travel = float(near[min(max(spheres, 1), near.size) - 1]) if near.size else np.inf
            return firm, travel, y_rod, k, int(np.count_nonzero(near <= gap))

        firm, travel, y0, k, touching = score(asm)
        best = (asm, 0, travel if firm else np.inf, 0.0, touching)
        state, removed = asm, 0
        while spheres > 1 and best[2] + best[3] > gap:
            keep = np.ones(state.n, bool)
            keep[k] = False
            before = state.n
            state, _ = clean_disc(_subset(state, keep), min_cluster_members, min_bonds,
                                  tolerance)
            removed += before - state.n
            if state.n == 0:
                break
            firm, travel, y_rod, k, touching = score(state)
            depth = abs(y0 - y_rod)
            if depth > max_depth:
                break
            if firm and travel + depth < best[2] + best[3]:
                best = (state, removed, travel, depth, touching)
        asm = best[0]
        seat[pole] = {"removed": best[1], "depth_m": best[3],
                      "travel_m": float(best[2]) if np.isfinite(best[2]) else None,
                      "touching": best[4]}
    return asm, seat


def cmod_gauge(asm: Assembly, diameter, kind="areas", gauge_length=None, area=(5e-3, 15e-3),
               max_fraction=0.8):
    """Particle ids of the two CMOD gauge groups (left, right) and the gauge length used.

    The default gauge length is 40 mm (areas) or 65 mm (spheres), scaled down to
    ``max_fraction * D`` for small discs (the areas shrink by the same factor).
    """
    nominal = gauge_length if gauge_length else (40e-3 if kind == "areas" else 65e-3)
    length = min(nominal, max_fraction * diameter)
    scale = length / nominal
    body = asm.phase != PHASE_LOAD
    ids = np.flatnonzero(body)
    sides = []
    for sign in (-1.0, 1.0):
        gx = sign * length / 2
        if kind == "areas":
            w, h = area[0] * scale, area[1] * scale
            inside = (np.abs(asm.x[ids] - gx) <= w / 2) & (np.abs(asm.y[ids]) <= h / 2)
            if inside.any():
                sides.append(ids[inside])
                continue
        nearest = np.argmin(np.hypot(asm.x[ids] - gx, asm.y[ids]))
        sides.append(ids[[nearest]])
    return sides[0], sides[1], length


def make_specimen(asm: Assembly, diameter, spec_cfg) -> Specimen:
    """Loading bodies and gauge for a disc already centred at (0, 0)."""
    rod = spec_cfg.get("rod_radius_mm")
    asm, top, bottom = add_loading(
        asm, diameter, spec_cfg["loading"], rod_radius=1e-3 * rod if rod else None,
        plate_width=spec_cfg["plate_width_fraction"] * diameter,
        plate_sphere_radius=0.5e-3 * spec_cfg["plate_sphere_diameter_mm"])
    gauge = spec_cfg.get("cmod_gauge_mm")
    left, right, length = cmod_gauge(asm, diameter, spec_cfg["cmod_kind"],
                                     1e-3 * gauge if gauge else None,
                                     tuple(1e-3 * np.asarray(spec_cfg["cmod_area_mm"])),
                                     spec_cfg["cmod_max_fraction"])
    return Specimen(asm, diameter, top, bottom, spec_cfg["loading"],
                    spec_cfg["stiffness_factor"], left, right, spec_cfg["cmod_kind"], length)


def write_specimen(path, spec: Specimen, inputs=(), parameters=None):
    """Write ``specimen_D{mm}.h5`` atomically (docs/file-formats.md)."""
    datasets = assembly_datasets(spec.asm)
    datasets.update({"loading/top": (spec.top, "label"), "loading/bottom": (spec.bottom, "label"),
                     "cmod/left": (spec.cmod_left, "label"),
                     "cmod/right": (spec.cmod_right, "label")})
    attrs = assembly_attrs(spec.asm)
    attrs.update({"diameter_m": spec.diameter, "loading/kind": spec.loading_kind,
                  "loading/stiffness_factor": spec.stiffness_factor,
                  "cmod/kind": spec.cmod_kind, "cmod/gauge_length_m": spec.gauge_length})
    rep = spec.cut_report
    if rep:
        attrs.update({"cut_fragments_dropped": rep["fragments_dropped"],
                      "cut_fragment_spheres_dropped": rep["fragment_spheres_dropped"],
                      "cut_loose_spheres_dropped": rep["loose_spheres_dropped"],
                      "loading/top_contacts": rep["contacts_top"],
                      "loading/bottom_contacts": rep["contacts_bottom"]})
        for pole, key in (("top", "loading/top_seat"), ("bottom", "loading/bottom_seat")):
            if pole in rep["seat"]:
                q = rep["seat"][pole]
                attrs[key + "_removed"] = q["removed"]
                attrs[key + "_depth_m"] = q["depth_m"]
                attrs[key + "_travel_m"] = np.nan if q["travel_m"] is None else q["travel_m"]
    return io.write_h5(path, datasets, attrs, inputs=inputs, parameters=parameters)


def run_cut(assembly_path, out_path, diameter, config, center=None, figure_path=None):
    """``ctdem cut``: read an assembly, cut a disc, add loading and gauge, write it."""
    if not np.isfinite(diameter) or diameter <= 0:
        raise InputError(None, "--diameter-mm", f"must be positive, got {diameter * 1e3:g}",
                         "give the disc diameter in mm")
    spec_cfg = config["specimen"]
    asm = read_assembly(assembly_path)
    if center is None and spec_cfg.get("center_mm") is not None:
        center = tuple(1e-3 * np.asarray(spec_cfg["center_mm"], float))
    disc = cut_disc(asm, diameter, center, source=str(assembly_path))
    if spec_cfg.get("thickness_mm"):
        disc.thickness = 1e-3 * spec_cfg["thickness_mm"]
    min_members = int(spec_cfg.get("min_cluster_members", 5))
    min_bonds = int(spec_cfg.get("min_bonds", 2))
    n_cut = disc.n
    disc, clean = clean_disc(disc, min_members, min_bonds)
    if disc.n == 0:
        raise InputError(assembly_path, "specimen.min_bonds",
                         "no sphere of the disc has enough bonds to stay",
                         "give a larger diameter or a smaller specimen.min_bonds")
    seat = {}
    if spec_cfg["loading"] == "rod":
        rod = spec_cfg.get("rod_radius_mm")
        disc, seat = seat_rods(disc, 1e-3 * rod if rod else 5.0 * diameter,
                               int(spec_cfg.get("rod_seat_spheres", 3)),
                               1e-3 * float(spec_cfg.get("rod_seat_gap_mm", 0.02)),
                               1e-3 * float(spec_cfg.get("rod_seat_max_depth_mm", 1.0)),
                               0.5 * spec_cfg.get("plate_width_fraction", 1 / 6) * diameter,
                               min_members, min_bonds)
    spec = make_specimen(disc, diameter, spec_cfg)
    spec.cut_report = dict(clean, spheres_cut=n_cut, spheres_kept=disc.n,
                           seat=seat, contacts_top=rod_contacts(spec.asm, spec.top),
                           contacts_bottom=rod_contacts(spec.asm, spec.bottom))
    log.info("cut D = %.0f mm: %d spheres, %d clusters, %s loading, CMOD gauge %.1f mm",
             diameter * 1e3, int((spec.asm.phase != PHASE_LOAD).sum()),
             spec.asm.cluster_mass.size, spec.loading_kind, spec.gauge_length * 1e3)
    log.info("cut D = %.0f mm: of %d spheres in the disc dropped %d in %d cluster fragments "
             "(< %d members), %d loosely held (< %d bonds) or off the main body; "
             "pole seats %s; loaders touch %d (top) and %d (bottom) spheres",
             diameter * 1e3, n_cut, clean["fragment_spheres_dropped"],
             clean["fragments_dropped"], min_members, clean["loose_spheres_dropped"],
             min_bonds, seat, spec.cut_report["contacts_top"],
             spec.cut_report["contacts_bottom"])
    write_specimen(out_path, spec, inputs=[assembly_path],
                   parameters={"specimen": spec_cfg, "diameter_m": diameter,
                               "center_m": center})
    if figure_path is not None:
        from ctdem import pack_figures
        pack_figures.specimen_figure(spec, figure_path)
    return spec


# --- CSV import ----------------------------------------------------------------------------

def read_packing_csv(path):
    """Read and check a packing CSV (``x_m, y_m, r_m[, phase, cluster]``)."""
    path = io.require_file(path)
    try:
        table = pd.read_csv(path, skipinitialspace=True)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(path, None, f"not a readable CSV ({exc.__class__.__name__})",
                         "write a header line x_m,y_m,r_m[,phase,cluster] and one row per "
                         "sphere") from None
    table.columns = [str(c).strip() for c in table.columns]
    missing = [c for c in ("x_m", "y_m", "r_m") if c not in table.columns]
    if missing:
        raise InputError(path, ", ".join(missing), "column missing",
                         "give columns x_m, y_m, r_m (metres), optional phase and cluster")
    if table.empty:
        raise InputError(path, None, "no rows", "add one row per sphere")
    values = {}
    for c in ("x_m", "y_m", "r_m"):
        col = pd.to_numeric(table[c], errors="coerce").to_numpy(float)
        bad = ~np.isfinite(col)
        if bad.any():
            raise InputError(path, c, f"{int(bad.sum())} values not finite numbers (first in "
                             f"data row {int(np.argmax(bad)) + 1})", "give every value in metres")
        values[c] = col
    if np.any(values["r_m"] <= 0):
        row = int(np.argmax(values["r_m"] <= 0)) + 1
        raise InputError(path, "r_m", f"non-positive radius in data row {row}",
                         "give every radius > 0 in metres")
    if "phase" in table.columns:
        names = table["phase"].astype(str).str.strip().str.lower()
        unknown = sorted(set(names) - set(CSV_PHASES))
        if unknown:
            raise InputError(path, "phase", f"unknown value {unknown[0]!r}",
                             "use matrix, aggregate, load_top or load_bottom")
        phase_names = names.to_numpy()
    else:
        phase_names = np.full(len(table), "matrix", object)
    if "cluster" in table.columns:
        cl = pd.to_numeric(table["cluster"], errors="coerce").to_numpy(float)
        if not np.all(np.isfinite(cl)) or np.any(cl != np.round(cl)) or np.any(cl < -1):
            raise InputError(path, "cluster", "values must be integers >= -1",
                             "give -1 for a free sphere, else the cluster number")
        cluster = cl.astype(np.int64)
    else:
        cluster = np.full(len(table), -1, np.int64)
    loading = np.isin(phase_names, ["load_top", "load_bottom"])
    if np.any(cluster[loading] >= 0):
        raise InputError(path, "cluster", "a loading row belongs to a cluster",
                         "give loading rows cluster -1")
    return values["x_m"], values["y_m"], values["r_m"], phase_names, cluster


def import_csv(path, config, loading=None) -> Specimen:
    """A specimen from a packing CSV; rows ``load_top``/``load_bottom`` are the loaders.

    The disc is centred on (0, 0) by the middle of its bounding box when it is off by more
    than 1e-3 D; D is twice the largest ``|centre| + r``.  Without loading rows the
    loading bodies are generated (``loading``, default ``specimen.loading``).  The stored
    ``bond_tolerance`` hint is 0: bonds where spheres touch or overlap, as YADE makes them
    by default (the solver's ``material.bond_tolerance`` overrides it).
    """
    x, y, r, names, cluster = read_packing_csv(path)
    pack_cfg, spec_cfg = config["pack"], config["specimen"]
    is_top = names == "load_top"
    is_bottom = names == "load_bottom"
    body = ~(is_top | is_bottom)
    if not body.any():
        raise InputError(path, "phase", "only loading rows", "add the specimen's spheres")
    if is_top.any() != is_bottom.any():
        raise InputError(path, "phase", "load_top and load_bottom must come together",
                         "mark both loading bodies, or neither")
    x0 = (np.min(x[body] - r[body]) + np.max(x[body] + r[body])) / 2
    y0 = (np.min(y[body] - r[body]) + np.max(y[body] + r[body])) / 2
    diameter = 2 * np.max(np.hypot(x[body] - x0, y[body] - y0) + r[body])
    if np.hypot(x0, y0) > 1e-3 * diameter:
        x, y = x - x0, y - y0
        log.info("%s: moved the disc centre from (%.4g, %.4g) m to (0, 0)", path, x0, y0)
    diameter = float(2 * np.max(np.hypot(x[body], y[body]) + r[body]))
    phase = np.array([CSV_PHASES[n] for n in names], np.uint8)
    density = float(pack_cfg["density_kg_m3"])
    thickness = spec_cfg.get("thickness_mm") or pack_cfg.get("thickness_mm")
    thickness = 1e-3 * thickness if thickness else float(2 * r[body].mean())
    # body spheres first, loading rows after, as a cut specimen
    order = np.concatenate([np.flatnonzero(body), np.flatnonzero(is_top),
                            np.flatnonzero(is_bottom)])
    cl = cluster[order]
    asm = Assembly(x[order], y[order], r[order], phase[order], cl.astype(np.int32),
                   np.empty(0), np.empty(0), np.empty(0), np.empty(0), density, thickness,
                   pack_cfg["mass_rule"], {"mesostructure": "import", "bond_tolerance": 0.0})
    n_body = int(body.sum())
    if is_top.any():
        asm = _subset(asm, np.arange(asm.n))
        top = np.arange(n_body, n_body + int(is_top.sum()))
        bottom = np.arange(top[-1] + 1, asm.n)
        kind = "rod" if top.size == 1 and bottom.size == 1 else "plates"
        gauge = spec_cfg.get("cmod_gauge_mm")
        left, right, length = cmod_gauge(asm, diameter, spec_cfg["cmod_kind"],
                                         1e-3 * gauge if gauge else None,
                                         tuple(1e-3 * np.asarray(spec_cfg["cmod_area_mm"])),
                                         spec_cfg["cmod_max_fraction"])
        return Specimen(asm, diameter, top, bottom, kind, spec_cfg["stiffness_factor"], left,
                        right, spec_cfg["cmod_kind"], length)
    asm = _subset(asm, np.arange(asm.n))
    cfg = dict(spec_cfg, loading=loading or spec_cfg["loading"])
    return make_specimen(asm, diameter, cfg)


def run_import(csv_path, out_path, config, loading=None, figure_path=None):
    """``ctdem import``: a specimen file from a packing CSV."""
    spec = import_csv(csv_path, config, loading)
    log.info("imported %d spheres (%d clusters), D = %.1f mm, %s loading",
             int((spec.asm.phase != PHASE_LOAD).sum()), spec.asm.cluster_mass.size,
             spec.diameter * 1e3, spec.loading_kind)
    write_specimen(out_path, spec, inputs=[csv_path],
                   parameters={"specimen": config["specimen"], "pack": config["pack"],
                               "loading": loading})
    if figure_path is not None:
        from ctdem import pack_figures
        pack_figures.specimen_figure(spec, figure_path)
    return spec
