"""The quality of a packing: contacts, coordination, overlaps, grading, outline deviation."""

from __future__ import annotations

import logging

import numpy as np

from ctdem.codes import PHASE_AGGREGATE, PHASE_MATRIX
from ctdem.formats.assembly import Assembly
from ctdem.pack import _kernels as K
from ctdem.pack.front import Domain
from ctdem.pack.grading import Grading, achieved_shares, clipped

__all__ = ["contacts", "packing_report", "graded_report", "add_graded_report",
           "warn_grading_error", "outline_deviation"]


log = logging.getLogger(__name__)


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


def warn_grading_error(report, source):
    """Warn when the packing missed its grading (a class that does not fit the domain).

    Parameters
    ----------
    report : dict
        A packing report (:func:`packing_report`, with :func:`add_graded_report`).
    source : str
        The input named in the warning.
    """
    err = report.get("grading_error_max", 0.0)
    if err > 0.05:
        log.warning("%s: a grading class is %.0f %% off its request (%s); the domain may be "
                    "too small or narrow for the largest class", source, 100 * err,
                    ", ".join(f"{g['d_min_mm']:g}-{g['d_max_mm']:g} mm "
                              f"{g['achieved_percent']:.1f} % of {g['requested_percent']:.1f}"
                              for g in report.get("grading", [])
                              + report.get("grading_outside", [])))


def add_graded_report(report, asm, grading, source, keep_d_min=np.inf):
    """Add :func:`graded_report` to a graded packing's report, in place.

    Its grading rows replace those over all spheres (kept as ``grading_all``); nothing
    happens for a packing without graded resolution.

    Parameters
    ----------
    report : dict
        The packing's :func:`packing_report`.
    asm : Assembly
    grading : Grading
        The grading packed.
    source : str
        The input named in error messages.
    keep_d_min : float
        As in :func:`ctdem.pack.graded.graded_pack` (m): the grading's spheres from this
        diameter lie everywhere, not only in the band.
    """
    if "graded_band_width_m" not in asm.attrs:
        return
    coarse = clipped(grading, d_min=asm.attrs["graded_outside_d_min_m"], source=source,
                     field="pack.graded.outside_d_min_mm")
    report["grading_all"] = report.get("grading")
    report.update(graded_report(asm, clipped(grading, d_max=keep_d_min), coarse))
    log.info("graded: %d spheres in the band, %d outside; coordination %.2f at the band "
             "edges, %.2f elsewhere", report["band_spheres"], report["outside_spheres"],
             report["band_edge_coordination"] or 0.0, report["bulk_coordination"] or 0.0)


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
