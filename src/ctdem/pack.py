"""Stage 2, pack: a phase map (or a random grading) becomes an assembly of spheres.

From a phase map (``phases.h5``): every aggregate label becomes one rigid cluster of
spheres of one diameter filling the grain (:mod:`ctdem.clusters`); matrix spheres of the
configured grading fill the matrix pixels by an advancing front (:mod:`ctdem.packing`),
packed against the clusters; macro-voids and the outside stay empty.

Random mesostructure (paper Sect. 8): spheres of the random grading fill a disc (or a
rectangle); those of ``aggregate_min_diameter_mm`` and more are aggregates (phase 2,
free spheres whose contacts with the matrix are ITZ), the rest matrix.

Graded resolution (``pack.graded``): the grading's fine part only in a vertical band along
the loading axis, where the crack runs, the coarse part elsewhere
(:func:`ctdem.pack_graded.graded_pack`).

The result is written as ``assembly.h5`` (docs/file-formats.md) with a report of the
packing's quality (:func:`packing_report`).
"""

from __future__ import annotations

import json
import logging
import time
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage

from ctdem import io
from ctdem import _kernels_pack as K
from ctdem.clusters import cluster_properties, grain_spheres
from ctdem.errors import InputError
from ctdem.grading import Grading, achieved_shares, clipped, parse_grading
from ctdem.pack_graded import graded_pack
from ctdem.packing import Domain

__all__ = ["Assembly", "read_phases", "pack_phase_map", "pack_random", "packing_report",
           "graded_report", "write_assembly", "read_assembly", "run_pack",
           "run_pack_random"]

log = logging.getLogger(__name__)

PHASE_VOID, PHASE_MATRIX, PHASE_AGGREGATE, PHASE_LOAD, PHASE_OUTSIDE = 0, 1, 2, 3, 255


@dataclass
class Assembly:
    """Spheres of an assembly or specimen (SI units), with their rigid clusters."""

    x: np.ndarray
    y: np.ndarray
    r: np.ndarray
    phase: np.ndarray
    cluster: np.ndarray
    cluster_mass: np.ndarray
    cluster_inertia: np.ndarray
    cluster_x: np.ndarray
    cluster_y: np.ndarray
    density: float
    thickness: float
    mass_rule: str
    attrs: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        """Number of spheres."""
        return int(self.x.size)


# --- input ---------------------------------------------------------------------------------

def read_phases(path):
    """Read and check a phase map (``phases.h5``).

    Returns
    -------
    phase : (M, N) uint8 ndarray
    label : (M, N) int32 ndarray
    pixel_size : float
        m.

    Raises
    ------
    InputError
        Missing datasets, wrong units, missing or non-positive ``pixel_size_m``, shapes that
        differ, or phase codes outside {0, 1, 2, 255}.
    """
    data = io.read_datasets(path, ["phase", "aggregate_label"],
                            units={"phase": "label", "aggregate_label": "label"})
    attrs = io.read_attrs(path)
    size = attrs.get("pixel_size_m")
    if size is None or not np.isfinite(size) or not float(size) > 0:
        raise InputError(path, "pixel_size_m", f"missing or not positive ({size!r})",
                         "store the pixel size in m as a root attribute")
    phase = np.asarray(data["phase"])
    label = np.asarray(data["aggregate_label"]).astype(np.int32)
    if phase.ndim != 2 or phase.shape != label.shape:
        raise InputError(path, "/aggregate_label",
                         f"shape {label.shape} differs from /phase {phase.shape}",
                         "write both maps on the same 2-D pixel grid")
    bad = ~np.isin(phase, [PHASE_VOID, PHASE_MATRIX, PHASE_AGGREGATE, PHASE_OUTSIDE])
    if bad.any():
        raise InputError(path, "/phase", f"{int(bad.sum())} pixels with codes outside "
                         "{0, 1, 2, 255}", "use 0 void, 1 matrix, 2 aggregate, 255 outside")
    if not (phase == PHASE_MATRIX).any():
        raise InputError(path, "/phase", "no matrix pixels", "check the segmentation")
    return phase.astype(np.uint8), label, float(size)


# --- packing from a phase map -------------------------------------------------------------

def _signed_distance(mask, pixel_size):
    """Signed distance (m) from pixel centres to the outline of ``mask`` (pixel squares)."""
    inside = ndimage.distance_transform_edt(np.pad(mask, 1))[1:-1, 1:-1]
    outside = ndimage.distance_transform_edt(np.pad(~mask, 1, constant_values=True))[1:-1, 1:-1]
    return np.where(mask, inside - 0.5, -(outside - 0.5)) * pixel_size


def pixel_domain(mask, pixel_size) -> Domain:
    """The free region of the pixels of ``mask`` (row 0 at the top) in model coordinates."""
    n_rows, n_cols = mask.shape
    dist = _signed_distance(np.asarray(mask, bool), pixel_size)[::-1, :]
    return Domain(np.ascontiguousarray(dist), 0.5 * pixel_size, 0.5 * pixel_size, pixel_size,
                  (0.0, 0.0, n_cols * pixel_size, n_rows * pixel_size))


def _clusters_from_labels(phase, label, pixel_size, radius):
    """Member spheres of every grain: arrays x, y and the cluster index of each."""
    grains = np.where(phase == PHASE_AGGREGATE, label, 0)
    if (phase == PHASE_AGGREGATE).any() and not (grains > 0).any():
        grains, _ = ndimage.label(phase == PHASE_AGGREGATE)
    n_rows = phase.shape[0]
    ids = np.unique(grains[grains > 0])
    slices = ndimage.find_objects(grains)
    crops = []
    for gid in ids:
        sl = slices[gid - 1]
        if sl is None:
            continue
        origin = (sl[1].start * pixel_size, (n_rows - sl[0].stop) * pixel_size)
        crops.append((grains[sl] == gid, origin))
    # pass 1: the rings of every grain (never across an outline); pass 2: the spheres of thin
    # parts, kept off the other grains' spheres
    rings = [grain_spheres(mask, pixel_size, radius, origin, fill=False) for mask, origin in crops]
    final = list(rings)  # grain g's spheres: final once built, its rings before
    xs, ys, cs = [], [], []
    k = 0
    for g, (mask, origin) in enumerate(crops):
        x0, y0 = origin
        x1 = x0 + mask.shape[1] * pixel_size
        y1 = y0 + mask.shape[0] * pixel_size
        near_x, near_y = [], []
        for h, (px, py) in enumerate(final):
            if h == g:
                continue
            sel = (px > x0 - 2 * radius) & (px < x1 + 2 * radius)
            sel &= (py > y0 - 2 * radius) & (py < y1 + 2 * radius)
            near_x.append(px[sel])
            near_y.append(py[sel])
        obstacles = (np.concatenate(near_x), np.concatenate(near_y)) if near_x else None
        x, y = grain_spheres(mask, pixel_size, radius, origin, obstacles=obstacles)
        final[g] = (x, y)
        if x.size == 0:
            continue
        xs.append(x)
        ys.append(y)
        cs.append(np.full(x.size, k, np.int32))
        k += 1
    if not xs:
        return np.empty(0), np.empty(0), np.empty(0, np.int32)
    return np.concatenate(xs), np.concatenate(ys), np.concatenate(cs)


def _cluster_table(x, y, r, cluster, density, rule, resolution):
    n_clusters = int(cluster.max()) + 1 if cluster.size and cluster.max() >= 0 else 0
    table = np.zeros((4, n_clusters))
    order = np.argsort(cluster, kind="stable")
    bounds = np.searchsorted(cluster[order], np.arange(n_clusters + 1))
    for c in range(n_clusters):
        members = order[bounds[c]:bounds[c + 1]]
        table[:, c] = cluster_properties(x[members], y[members], r[members], density, rule,
                                         resolution)
    return table


def pack_phase_map(phase, label, pixel_size, pack_cfg, seed=None, source="phases.h5",
                   band_center_x=None):
    """Pack spheres into a phase map.

    Parameters
    ----------
    phase, label : (M, N) ndarray
        Phase codes and aggregate labels (docs/file-formats.md).
    pixel_size : float
        m.
    pack_cfg : dict
        The validated ``pack`` section of the configuration.
    seed : int, optional
        Overrides ``pack_cfg["seed"]``.
    source : str
        For error messages.
    band_center_x : float, optional
        x (m) of the graded band's centre when ``pack.graded.center_x_mm`` is null; default
        the field centre.

    Returns
    -------
    Assembly
    """
    grading = parse_grading(pack_cfg["matrix_grading"], source, "pack.matrix_grading")
    rng = np.random.default_rng(pack_cfg["seed"] if seed is None else seed)
    rc = 0.5e-3 * pack_cfg["cluster_sphere_diameter_mm"]
    cx, cy, ccl = _clusters_from_labels(phase, label, pixel_size, rc)
    cr = np.full(cx.size, rc)
    domain = pixel_domain(phase == PHASE_MATRIX, pixel_size)
    n_rows, n_cols = phase.shape
    default_x = 0.5 * n_cols * pixel_size if band_center_x is None else band_center_x
    mx, my, mr, graded = graded_pack(domain, grading, rng, pack_cfg.get("graded", {}),
                                     default_x, source, fixed_x=cx, fixed_y=cy, fixed_r=cr,
                                     domain_tol=1e-3 * pack_cfg["boundary_tolerance_mm"])
    x = np.concatenate([cx, mx])
    y = np.concatenate([cy, my])
    r = np.concatenate([cr, mr])
    ph = np.concatenate([np.full(cx.size, PHASE_AGGREGATE, np.uint8),
                         np.full(mx.size, PHASE_MATRIX, np.uint8)])
    cl = np.concatenate([ccl, np.full(mx.size, -1, np.int32)]).astype(np.int32)
    density = float(pack_cfg["density_kg_m3"])
    table = _cluster_table(x, y, r, cl, density, pack_cfg["mass_rule"],
                           pack_cfg["union_resolution"])
    d_agg = _largest_grain(label, phase, pixel_size)
    attrs = {"mesostructure": "ct", "field_m": [0.0, 0.0, n_cols * pixel_size,
                                                   n_rows * pixel_size],
             "pixel_size_m": pixel_size, "d_max_m": max(d_agg, float(2 * r.max())), **graded}
    return _make_assembly(x, y, r, ph, cl, table, density, pack_cfg, attrs)


def _largest_grain(label, phase, pixel_size):
    grains = np.where(phase == PHASE_AGGREGATE, label, 0)
    if not (grains > 0).any():
        return 0.0
    areas = np.bincount(grains.ravel())[1:]
    return float(np.sqrt(4 * areas.max() / np.pi) * pixel_size)


def _default_thickness(x, r, cl, attrs):
    """L (m): the mean diameter of the free spheres; with graded resolution, of those centred
    in the fine band, so that sigma = 2P/(pi D L) compares with the packing without a band."""
    free = cl < 0
    if "graded_band_width_m" in attrs:
        in_band = np.abs(x - attrs["graded_band_center_x_m"]) < attrs["graded_band_width_m"] / 2
        if (free & in_band).any():
            free = free & in_band
    return float(2 * np.mean(r[free]) if free.any() else 2 * r.mean())


def _make_assembly(x, y, r, ph, cl, table, density, pack_cfg, attrs):
    thickness = pack_cfg.get("thickness_mm")
    thickness = 1e-3 * thickness if thickness else _default_thickness(x, r, cl, attrs)
    attrs = dict(attrs, bond_tolerance=float(pack_cfg["bond_tolerance"]))
    return Assembly(x, y, r, ph, cl, table[0], table[1], table[2], table[3], density,
                    float(thickness), pack_cfg["mass_rule"], attrs)


# --- random mesostructure ------------------------------------------------------------------

def random_domain(width, height=None, spacing=None) -> Domain:
    """A disc of diameter ``width`` (``height`` None) or a rectangle, centred at (0, 0)."""
    spacing = spacing or min(0.5e-3, width / 200)
    half_w = width / 2
    half_h = (height if height else width) / 2
    gx = np.arange(-half_w - spacing, half_w + 2 * spacing, spacing)
    gy = np.arange(-half_h - spacing, half_h + 2 * spacing, spacing)
    X, Y = np.meshgrid(gx, gy)
    if height is None:
        dist = half_w - np.hypot(X, Y)
    else:
        dist = np.minimum(half_w - np.abs(X), half_h - np.abs(Y))
    return Domain(np.ascontiguousarray(dist), gx[0], gy[0], spacing,
                  (-half_w, -half_h, half_w, half_h))


def pack_random(diameter, pack_cfg, seed=None, source="config"):
    """A random 3-phase mesostructure (paper Sect. 8) in a disc of ``diameter`` m.

    With ``pack.random.shape: rectangle`` the domain is ``diameter`` wide and
    ``pack.random.height_mm`` high.  Spheres of ``aggregate_min_diameter_mm`` and more are
    aggregates (phase 2, cluster -1); the others matrix; no voids.  ``pack.graded`` applies
    to the random grading, the band centred at x = 0 unless ``center_x_mm`` is set.
    """
    rcfg = pack_cfg["random"]
    grading = parse_grading(rcfg["grading"], source, "pack.random.grading")
    rng = np.random.default_rng(pack_cfg["seed"] if seed is None else seed)
    height = 1e-3 * rcfg["height_mm"] if rcfg["shape"] == "rectangle" else None
    domain = random_domain(diameter, height)
    d_agg = 1e-3 * rcfg["aggregate_min_diameter_mm"]
    graded_cfg = pack_cfg.get("graded", {})
    d_out_mm = graded_cfg.get("outside_d_min_mm", 0.7)
    if graded_cfg.get("band_width_mm") is not None and d_out_mm >= 1e3 * d_agg:
        raise InputError(source, "pack.graded.outside_d_min_mm",
                         f"{d_out_mm:g} mm leaves no matrix outside the band (aggregates "
                         f"from {1e3 * d_agg:g} mm)",
                         "give a diameter below pack.random.aggregate_min_diameter_mm")
    x, y, r, graded = graded_pack(domain, grading, rng, graded_cfg, 0.0, source,
                                  keep_d_min=d_agg)
    agg = 2 * r >= d_agg * (1 - 1e-12)
    ph = np.where(agg, PHASE_AGGREGATE, PHASE_MATRIX).astype(np.uint8)
    cl = np.full(x.size, -1, np.int32)
    table = np.zeros((4, 0))
    half_h = (height or diameter) / 2
    attrs = {"mesostructure": "random", "field_m": [-diameter / 2, -half_h, diameter / 2, half_h],
             "d_max_m": float(2 * r.max()), "random_shape": rcfg["shape"], **graded}
    return _make_assembly(x, y, r, ph, cl, table, float(pack_cfg["density_kg_m3"]),
                          dict(pack_cfg, bond_tolerance=rcfg["bond_tolerance"]), attrs)


# --- quality report ------------------------------------------------------------------------

def contacts(x, y, r, factor):
    """Pairs (i, j, gap) with centre distance below ``factor (r_i + r_j)``."""
    x = np.ascontiguousarray(x, float)
    y = np.ascontiguousarray(y, float)
    r = np.ascontiguousarray(r, float)
    if x.size < 2:
        return np.empty(0, np.int64), np.empty(0, np.int64), np.empty(0)
    cs = max(float(np.quantile(2 * r, 0.75)) * factor, 1e-9)
    pad = (factor - 1) * r.max() + r.max()
    x0, y0 = x.min() - pad, y.min() - pad
    nx = int(np.ceil((x.max() + pad - x0) / cs)) + 1
    ny = int(np.ceil((y.max() + pad - y0) / cs)) + 1
    return K.contact_pairs(x, y, r, factor, x0, y0, cs, nx, ny)


def packing_report(asm: Assembly, grading: Grading | None = None, domain: Domain | None = None,
                   free_area=None) -> dict:
    """Quality figures of a packing.

    Returns
    -------
    dict
        ``particles``, ``clusters``; ``coordination`` = 2 contacts / bodies, the mean
        number of contacts per particle that moves as one (a free sphere or a rigid
        cluster), contacts counted within the bond tolerance between spheres of different
        bodies -- the definition of the solver's ``/series/coordination``
        (docs/file-formats.md); ``coordination_free`` = mean contacts per free sphere;
        ``coordination_all`` = 2 contacts / all spheres (cluster members counted one by
        one); ``coordination_interior``, the first without the bodies (free spheres,
        cluster centroids) within 4 largest radii of the field's edge;
        ``overlap_max``, ``overlap_mean``
        (over the smaller radius, touching pairs of different bodies); ``grading``
        (requested and achieved area share per class); ``filled_fraction`` (free-sphere
        area over ``free_area``); ``boundary_crossing_max_m``.
    """
    factor = 1.0 + asm.attrs.get("bond_tolerance", 0.0)
    i, j, gap = contacts(asm.x, asm.y, asm.r, factor)
    other = (asm.cluster[i] < 0) | (asm.cluster[i] != asm.cluster[j])
    i, j, gap = i[other], j[other], gap[other]
    free = asm.cluster < 0
    count = np.bincount(i, minlength=asm.n) + np.bincount(j, minlength=asm.n)
    n_clusters = int(asm.cluster_mass.size)
    # contacts per body: a free sphere is body k, cluster c is body n + c
    body = np.where(free, np.arange(asm.n), asm.n + asm.cluster.astype(np.int64))
    body_count = np.bincount(body[i], minlength=asm.n + n_clusters) + np.bincount(
        body[j], minlength=asm.n + n_clusters)
    rmin = np.minimum(asm.r[i], asm.r[j])
    ov = np.clip(-gap, 0, None) / rmin
    touching = gap <= 1e-9 * rmin
    out = {
        "particles": asm.n,
        "free_spheres": int(free.sum()),
        "cluster_members": int((~free).sum()),
        "clusters": int(asm.cluster_mass.size),
        "bond_tolerance": factor - 1.0,
        "contacts": int(i.size),
        "coordination": float(2 * i.size / max(int(free.sum()) + n_clusters, 1)),
        "coordination_free": float(count[free].mean()) if free.any() else 0.0,
        "coordination_all": float(2 * i.size / max(asm.n, 1)),
        "overlap_max": float(ov.max()) if ov.size else 0.0,
        "overlap_mean": float(ov[touching].mean()) if touching.any() else 0.0,
        "density_per_mm2": None,
    }
    field = asm.attrs.get("field_m")
    if field is not None and free.any():
        f = np.asarray(field, float)
        margin = 4 * float(asm.r[free].max())
        inner = free & (asm.x > f[0] + margin) & (asm.x < f[2] - margin)
        inner &= (asm.y > f[1] + margin) & (asm.y < f[3] - margin)
        if asm.attrs.get("random_shape") == "disc":
            inner = free & (np.hypot(asm.x, asm.y) < f[2] - margin)
        bx, by = asm.cluster_x, asm.cluster_y
        inner_cl = (bx > f[0] + margin) & (bx < f[2] - margin)
        inner_cl &= (by > f[1] + margin) & (by < f[3] - margin)
        if asm.attrs.get("random_shape") == "disc":
            inner_cl = np.hypot(bx, by) < f[2] - margin
        if inner.any():
            inner_bodies = np.concatenate([body_count[:asm.n][inner],
                                           body_count[asm.n:][inner_cl]])
            out["coordination_interior"] = float(inner_bodies.mean())
    if grading is not None:
        out["grading"] = _grading_rows(asm.r[free], grading)
        out["grading_error_max"] = max(g["relative_error"] for g in out["grading"])
    if free_area:
        out["filled_fraction"] = float(np.sum(np.pi * asm.r[free] ** 2) / free_area)
        out["density_per_mm2"] = float(free.sum() / (free_area * 1e6))
    if domain is not None:
        d = np.array([K.domain_distance(px, py, domain.dist, domain.gx0, domain.gy0, domain.gh)
                      for px, py in zip(asm.x[free], asm.y[free])])
        out["boundary_crossing_max_m"] = float(max(0.0, np.max(asm.r[free] - d)))
    return out


def _grading_rows(radius, grading: Grading):
    """Requested and achieved area share per class of spheres of ``radius`` (report rows)."""
    ach = achieved_shares(radius, grading)
    return [{"d_min_mm": 1e3 * lo, "d_max_mm": 1e3 * hi, "requested_percent": 100 * s,
             "achieved_percent": 100 * a, "relative_error": float(abs(a - s) / s)}
            for lo, hi, s, a in zip(grading.d_min, grading.d_max, grading.share, ach)]


def graded_report(asm: Assembly, grading: Grading, coarse: Grading) -> dict:
    """Quality figures of a graded packing (``graded_*`` attrs set), by sphere position.

    Parameters
    ----------
    asm : Assembly
        A graded packing.
    grading, coarse : Grading
        The band's grading (in the random mesostructure, its matrix part: the aggregates
        come from the coarse pass) and the coarse one outside.

    Returns
    -------
    dict
        ``band_spheres``, ``outside_spheres`` (free spheres by centre); ``grading`` (band
        spheres against ``grading``) and ``grading_outside`` (the others against ``coarse``),
        ``grading_error_max`` over both.  Contacts are pairs of different bodies within the
        bond tolerance; d_c, the coarse diameter, is that of the largest free matrix sphere
        outside the band, and spheres within 2 d_c of the field's edge are left out:
        ``band_edge_coordination``, the mean contacts per free matrix sphere within d_c of a
        band edge, ``bulk_coordination`` the same for the others (``band_edge_spheres``,
        ``bulk_spheres`` of them); ``band_edge_contacts_per_mm``, the contacts crossing the
        band edges per mm of edge, ``band_center_contacts_per_mm`` and
        ``outside_contacts_per_mm``, the same across the band's centre line and the lines
        2 d_c beyond the edges (None where a line leaves the field).  A plane of missing
        contacts at the band edges shows as the edge figures well below the others.
    """
    half = 0.5 * asm.attrs["graded_band_width_m"]
    center_x = asm.attrs["graded_band_center_x_m"]
    offset = np.abs(asm.x - center_x)
    free = asm.cluster < 0
    band = free & (offset < half)
    outside = free & ~band
    matrix = free & (asm.phase == PHASE_MATRIX)
    d_coarse = 2 * float(asm.r[matrix & outside].max()) if (matrix & outside).any() else 0.0
    i, j, _ = contacts(asm.x, asm.y, asm.r, 1.0 + asm.attrs.get("bond_tolerance", 0.0))
    other = (asm.cluster[i] < 0) | (asm.cluster[i] != asm.cluster[j])
    i, j = i[other], j[other]
    count = np.bincount(i, minlength=asm.n) + np.bincount(j, minlength=asm.n)
    f = np.asarray(asm.attrs["field_m"], float)
    margin = 2 * d_coarse
    disc = asm.attrs.get("random_shape") == "disc"
    if disc:
        inner = np.hypot(asm.x, asm.y) < f[2] - margin
    else:
        inner = (asm.x > f[0] + margin) & (asm.x < f[2] - margin)
        inner &= (asm.y > f[1] + margin) & (asm.y < f[3] - margin)
    edge = matrix & inner & (np.abs(offset - half) < d_coarse)
    bulk = matrix & inner & ~edge
    lo, hi = np.minimum(asm.x[i], asm.x[j]), np.maximum(asm.x[i], asm.x[j])

    def per_mm(offset_x):
        """Contacts crossing x = x_c -/+ offset_x per mm of the two lines, None outside."""
        lines = center_x + np.array([-offset_x, offset_x])
        if disc:
            if np.any(np.abs(lines) > f[2] - margin):
                return None
            length = 2 * np.sqrt(f[2] ** 2 - lines ** 2)
        else:
            if np.any((lines < f[0] + margin) | (lines > f[2] - margin)):
                return None
            length = np.full(2, f[3] - f[1])
        crossing = sum(int(np.sum((lo < x) & (hi > x))) for x in lines)
        return float(crossing / (1e3 * length.sum()))

    out = {"band_spheres": int(band.sum()), "outside_spheres": int(outside.sum()),
           "grading": _grading_rows(asm.r[band], grading),
           "grading_outside": _grading_rows(asm.r[outside], coarse),
           "band_edge_spheres": int(edge.sum()), "bulk_spheres": int(bulk.sum()),
           "band_edge_coordination": float(count[edge].mean()) if edge.any() else None,
           "bulk_coordination": float(count[bulk].mean()) if bulk.any() else None,
           "band_center_contacts_per_mm": per_mm(0.0),
           "band_edge_contacts_per_mm": per_mm(half),
           "outside_contacts_per_mm": per_mm(half + 2 * d_coarse)}
    out["grading_error_max"] = max(g["relative_error"]
                                   for g in out["grading"] + out["grading_outside"])
    return out


# --- files ---------------------------------------------------------------------------------

def assembly_datasets(asm: Assembly) -> dict:
    """The datasets of an assembly file (docs/file-formats.md)."""
    return {
        "particles/x": (asm.x, "m"), "particles/y": (asm.y, "m"), "particles/r": (asm.r, "m"),
        "particles/phase": (asm.phase.astype(np.uint8), "label"),
        "particles/cluster": (asm.cluster.astype(np.int32), "label"),
        "clusters/mass": (asm.cluster_mass, "kg"), "clusters/inertia": (asm.cluster_inertia,
                                                                        "kg m^2"),
        "clusters/x": (asm.cluster_x, "m"), "clusters/y": (asm.cluster_y, "m"),
    }


def assembly_attrs(asm: Assembly) -> dict:
    """Root and ``/clusters`` attributes of an assembly file (docs/file-formats.md)."""
    attrs = {"density_kg_m3": asm.density, "thickness_m": asm.thickness,
             "clusters/density_kg_m3": asm.density, "clusters/mass_rule": asm.mass_rule}
    for key, value in asm.attrs.items():
        attrs[key] = value
    return attrs


def write_assembly(path, asm: Assembly, inputs=(), parameters=None):
    """Write ``assembly.h5`` atomically."""
    return io.write_h5(path, assembly_datasets(asm), assembly_attrs(asm), inputs=inputs,
                       parameters=parameters)


def read_assembly(path) -> Assembly:
    """Read an assembly or specimen file, checking datasets and units."""
    names = {"particles/x": "m", "particles/y": "m", "particles/r": "m",
             "particles/phase": "label", "particles/cluster": "label", "clusters/mass": "kg",
             "clusters/inertia": "kg m^2", "clusters/x": "m", "clusters/y": "m"}
    d = io.read_datasets(path, list(names), units=names)
    attrs = io.read_attrs(path)
    for key in ("density_kg_m3", "thickness_m"):
        if key not in attrs:
            raise InputError(path, key, "root attribute missing", "regenerate with `ctdem pack`")
    rule = io.read_attrs(path, "clusters").get("mass_rule", "union")
    extra = {k: v for k, v in attrs.items()
             if k not in ("density_kg_m3", "thickness_m", "ctdem_version", "created_utc",
                          "inputs", "parameters")}
    return Assembly(d["particles/x"].astype(float), d["particles/y"].astype(float),
                    d["particles/r"].astype(float), d["particles/phase"].astype(np.uint8),
                    d["particles/cluster"].astype(np.int32), d["clusters/mass"],
                    d["clusters/inertia"], d["clusters/x"], d["clusters/y"],
                    float(attrs["density_kg_m3"]), float(attrs["thickness_m"]), rule, extra)


def _check_report(report, source):
    """Warn when the packing missed its grading (a class that does not fit the domain)."""
    err = report.get("grading_error_max", 0.0)
    if err > 0.05:
        log.warning("%s: a grading class is %.0f %% off its request (%s); the domain may be "
                    "too small or narrow for the largest class", source, 100 * err,
                    ", ".join(f"{g['d_min_mm']:g}-{g['d_max_mm']:g} mm "
                              f"{g['achieved_percent']:.1f} % of {g['requested_percent']:.1f}"
                              for g in report.get("grading", [])
                              + report.get("grading_outside", [])))


def _add_graded_report(report, asm, grading, source, keep_d_min=np.inf):
    """Add :func:`graded_report` to a graded packing's report, its grading rows replacing
    those over all spheres (kept as ``grading_all``); ``keep_d_min`` as in
    :func:`graded_pack`."""
    if "graded_band_width_m" not in asm.attrs:
        return
    coarse = clipped(grading, d_min=asm.attrs["graded_outside_d_min_m"], source=source,
                     field="pack.graded.outside_d_min_mm")
    report["grading_all"] = report.get("grading")
    report.update(graded_report(asm, clipped(grading, d_max=keep_d_min), coarse))
    log.info("graded: %d spheres in the band, %d outside; coordination %.2f at the band "
             "edges, %.2f elsewhere", report["band_spheres"], report["outside_spheres"],
             report["band_edge_coordination"] or 0.0, report["bulk_coordination"] or 0.0)


def _write_report(path, report):
    if path is None:
        return
    with io.atomic_path(path) as tmp:
        tmp.write_text(json.dumps(report, indent=2, sort_keys=True))


def run_pack(phases_path, out_path, config, report_path=None, figure_dir=None, seed=None):
    """``ctdem pack PHASES.h5``: read, pack, check, write assembly (+ report, figures)."""
    phase, label, pixel_size = read_phases(phases_path)
    pack_cfg = config["pack"]
    disc_center = config.get("specimen", {}).get("center_mm")
    band_x = None if disc_center is None else 1e-3 * float(disc_center[0])
    start = time.perf_counter()
    asm = pack_phase_map(phase, label, pixel_size, pack_cfg, seed=seed, source=str(phases_path),
                         band_center_x=band_x)
    wall = time.perf_counter() - start
    grading = parse_grading(pack_cfg["matrix_grading"], phases_path, "pack.matrix_grading")
    matrix_area = float(np.count_nonzero(phase == PHASE_MATRIX)) * pixel_size**2
    report = packing_report(asm, grading, pixel_domain(phase == PHASE_MATRIX, pixel_size),
                            matrix_area)
    report["wall_s"] = wall
    report["outline_deviation_max_m"] = outline_deviation(asm, phase, label, pixel_size)
    _add_graded_report(report, asm, grading, phases_path)
    _check_report(report, phases_path)
    log.info("packed %d spheres (%d clusters) in %.1f s; coordination %.2f; filled %.3f",
             asm.n, report["clusters"], wall, report["coordination"],
             report["filled_fraction"])
    write_assembly(out_path, asm, inputs=[phases_path], parameters={"pack": pack_cfg})
    _write_report(report_path, report)
    if figure_dir is not None:
        from ctdem import pack_figures
        pack_figures.assembly_figure(asm, f"{figure_dir}/assembly.png", phase=phase,
                                     pixel_size=pixel_size)
        pack_figures.grading_figure(report, f"{figure_dir}/grading.png")
    return asm, report


def run_pack_random(diameter, out_path, config, seed=None, report_path=None, figure_dir=None,
                    source="config"):
    """``ctdem pack --random``: pack a random mesostructure and write the assembly."""
    if not np.isfinite(diameter) or diameter <= 0:
        raise InputError(None, "--diameter-mm", f"must be positive, got {diameter * 1e3:g}",
                         "give the disc diameter in mm")
    pack_cfg = config["pack"]
    start = time.perf_counter()
    asm = pack_random(diameter, pack_cfg, seed=seed, source=source)
    wall = time.perf_counter() - start
    rcfg = pack_cfg["random"]
    grading = parse_grading(rcfg["grading"], source, "pack.random.grading")
    if rcfg["shape"] == "rectangle":
        area = diameter * 1e-3 * rcfg["height_mm"]
    else:
        area = np.pi * diameter**2 / 4
    report = packing_report(asm, grading, random_domain(diameter, 1e-3 * rcfg["height_mm"]
                                                        if rcfg["shape"] == "rectangle"
                                                        else None), area)
    report["wall_s"] = wall
    _add_graded_report(report, asm, grading, source, 1e-3 * rcfg["aggregate_min_diameter_mm"])
    _check_report(report, source)
    log.info("random mesostructure D = %.0f mm: %d spheres in %.1f s; coordination %.2f",
             diameter * 1e3, asm.n, wall, report["coordination"])
    write_assembly(out_path, asm, parameters={"pack": pack_cfg, "diameter_m": diameter,
                                              "seed": seed})
    _write_report(report_path, report)
    if figure_dir is not None:
        from ctdem import pack_figures
        pack_figures.assembly_figure(asm, f"{figure_dir}/assembly.png")
        pack_figures.grading_figure(report, f"{figure_dir}/grading.png")
    return asm, report


def outline_deviation(asm: Assembly, phase, label, pixel_size) -> float:
    """Largest distance (m) between a grain's outline and its cluster's surface.

    Sampled at the outer edge midpoints of every boundary pixel of every grain that became
    a cluster (edges towards non-grain pixels): the signed distance to the union of the
    cluster spheres is taken there.
    """
    grains = np.where(phase == PHASE_AGGREGATE, label, 0)
    if asm.cluster_mass.size == 0 or not (grains > 0).any():
        return 0.0
    members = asm.cluster >= 0
    mx, my, mr = asm.x[members], asm.y[members], asm.r[members]
    n_rows = grains.shape[0]
    worst = 0.0
    edge = grains > 0
    padded = np.pad(grains, 1)
    for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1)):
        neighbour = padded[1 + dr:1 + dr + grains.shape[0], 1 + dc:1 + dc + grains.shape[1]]
        rows, cols = np.nonzero(edge & (neighbour == 0))  # edges to other grains are inside
        if rows.size == 0:
            continue
        qx = (cols + 0.5 + 0.5 * dc) * pixel_size
        qy = (n_rows - rows - 0.5 - 0.5 * dr) * pixel_size
        gaps = _union_distance(qx, qy, mx, my, mr)
        worst = max(worst, float(np.max(np.abs(gaps))))
    return worst


def _union_distance(qx, qy, x, y, r):
    """Signed distance from points to the union of discs (negative inside), chunked."""
    reach = 4e-3
    out = np.empty(qx.size)
    x0, y0 = min(x.min(), qx.min()) - reach, min(y.min(), qy.min()) - reach
    cs = 1e-3
    nx = int(np.ceil((max(x.max(), qx.max()) + reach - x0) / cs)) + 1
    ny = int(np.ceil((max(y.max(), qy.max()) + reach - y0) / cs)) + 1
    out[:] = K.surface_gaps(np.ascontiguousarray(qx, float), np.ascontiguousarray(qy, float),
                            x, y, r, reach, x0, y0, cs, nx, ny)
    return out
