"""Packing a phase map: every grain one rigid cluster, matrix spheres around them."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX
from ctdem.formats.assembly import Assembly
from ctdem.pack.clusters import cluster_properties, grain_spheres
from ctdem.pack.front import Domain
from ctdem.pack.graded import graded_pack
from ctdem.pack.grading import parse_grading

__all__ = ["pixel_domain", "pack_phase_map", "make_assembly", "default_thickness"]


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
    return make_assembly(x, y, r, ph, cl, table, density, pack_cfg, attrs)


def _largest_grain(label, phase, pixel_size):
    grains = np.where(phase == PHASE_AGGREGATE, label, 0)
    if not (grains > 0).any():
        return 0.0
    areas = np.bincount(grains.ravel())[1:]
    return float(np.sqrt(4 * areas.max() / np.pi) * pixel_size)


def default_thickness(x, r, cl, attrs):
    """L (m): the mean diameter of the free spheres.

    With graded resolution (``graded_band_*`` in ``attrs``), of those centred in the fine
    band, so that sigma = 2P/(pi D L) compares with the packing without a band.
    """
    free = cl < 0
    if "graded_band_width_m" in attrs:
        in_band = np.abs(x - attrs["graded_band_center_x_m"]) < attrs["graded_band_width_m"] / 2
        if (free & in_band).any():
            free = free & in_band
    return float(2 * np.mean(r[free]) if free.any() else 2 * r.mean())


def make_assembly(x, y, r, ph, cl, table, density, pack_cfg, attrs) -> Assembly:
    """An :class:`Assembly` of packed spheres, with the thickness and hints of ``pack_cfg``.

    Parameters
    ----------
    x, y, r : (N,) ndarray
        Centres and radii (m).
    ph, cl : (N,) ndarray
        Phase codes (``PHASE_*``) and cluster indices (-1 free).
    table : (4, C) ndarray
        Cluster mass (kg), inertia (kg m^2), centroid x and y (m).
    density : float
        kg/m^3.
    pack_cfg : dict
        The ``pack`` section: ``thickness_mm`` (null: :func:`default_thickness`),
        ``bond_tolerance`` and ``mass_rule``.
    attrs : dict
        The informative attributes (``mesostructure``, ``field_m``, ...).
    """
    thickness = pack_cfg.get("thickness_mm")
    thickness = 1e-3 * thickness if thickness else default_thickness(x, r, cl, attrs)
    attrs = dict(attrs, bond_tolerance=float(pack_cfg["bond_tolerance"]))
    return Assembly(x, y, r, ph, cl, table[0], table[1], table[2], table[3], density,
                    float(thickness), pack_cfg["mass_rule"], attrs)
