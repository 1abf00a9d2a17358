"""Rigid aggregate clusters: spheres filling a grain's shape, and the body's mass and inertia.

A grain (one label of ``/aggregate_label``) becomes concentric rings of overlapping spheres
whose centres run along the iso-lines of the distance to the outline (one radius deep, then
every 1.6 radii), so the union's surface follows the outline closely and the inside is full;
parts thinner than a sphere get spheres on their medial axis, and no grain pixel centre is
left more than half a pixel outside the union.

Mass rules (physics-spec.md section 4.3): ``union`` integrates the union of the member
spheres (3-D spheres with centres in one plane, overlaps counted once); ``yade_sum`` sums
the members as YADE's ``Clump::updateProperties`` does (overlaps counted twice).
"""

from __future__ import annotations

import logging

import numpy as np
from scipy import ndimage
from skimage import measure, morphology

from ctdem.pack._kernels import union_moments

__all__ = ["grain_spheres", "cluster_properties", "MASS_RULES"]

log = logging.getLogger(__name__)

MASS_RULES = ("union", "yade_sum")


def _inside_distance(mask, pixel_size):
    """Distance (m) from each pixel centre to the outline of ``mask`` (pixel squares)."""
    padded = np.pad(mask, 1)
    edt = ndimage.distance_transform_edt(padded)[1:-1, 1:-1] * pixel_size
    return np.where(mask, edt - 0.5 * pixel_size, 0.0)


def grain_spheres(mask, pixel_size, radius, origin=(0.0, 0.0), fill=True, obstacles=None):
    """Centres of spheres of one radius that fill a grain.

    Parameters
    ----------
    mask : (M, N) bool ndarray
        The grain's pixels (row 0 at the top), usually a crop of the label image.
    pixel_size : float
        Pixel size in m.
    radius : float
        Sphere radius in m.
    origin : (float, float)
        Coordinates (m) of the lower-left corner of ``mask``'s pixel (M-1, 0).
    fill : bool
        Add the spheres of thin parts and uncovered pixels (else only the rings).
    obstacles : (ndarray, ndarray), optional
        Centres of spheres of the same radius of other clusters: the added spheres do not
        overlap them (the rings never reach across the outline).

    Returns
    -------
    x, y : (K,) ndarray
        Sphere centres (m); empty when the mask is empty.
    """
    mask = np.asarray(mask, bool)
    if not mask.any():
        return np.empty(0), np.empty(0)
    n_rows = mask.shape[0]
    pad = 2
    inside = _inside_distance(np.pad(mask, pad), pixel_size)

    def to_xy(rows, cols):
        x = origin[0] + (np.asarray(cols) - pad + 0.5) * pixel_size
        y = origin[1] + (n_rows - (np.asarray(rows) - pad) - 0.5) * pixel_size
        return x, y

    xs, ys = [], []
    # concentric rings: centres on the iso-lines at depth r, r + 1.6 r, ... spaced by one
    # radius along each line, so the outer surface follows the outline and the inside is full
    deepest = float(inside.max())
    depth = radius
    while depth <= deepest:
        for contour in measure.find_contours(inside, depth):
            seg = np.hypot(*np.diff(contour, axis=0).T) * pixel_size
            length = np.concatenate([[0.0], np.cumsum(seg)])
            if length[-1] <= 0:
                continue
            count = max(int(np.ceil(length[-1] / radius)), 1)
            s = np.linspace(0.0, length[-1], count, endpoint=False)
            x, y = to_xy(np.interp(s, length, contour[:, 0]),
                         np.interp(s, length, contour[:, 1]))
            xs.append(x)
            ys.append(y)
        depth += 1.6 * radius
    # parts thinner than a sphere, and any pixel left more than one radius from every centre:
    # more spheres, medial-axis pixels first (deepest first), then the other grain pixels
    if not fill:
        return (np.concatenate(xs), np.concatenate(ys)) if xs else (np.empty(0), np.empty(0))
    skeleton = morphology.skeletonize(inside > 0)
    grain = inside > 0
    keys = np.where(skeleton, 1.0, 0.0) + inside / (inside.max() + 1e-300) * 0.5
    rows, cols = np.nonzero(grain)
    order = np.argsort(-keys[rows, cols], kind="stable")
    qx, qy = to_xy(rows[order], cols[order])
    dmin = np.full(qx.size, np.inf)
    if xs:
        ax, ay = np.concatenate(xs), np.concatenate(ys)
        for k in range(0, ax.size, 256):
            d2 = (qx[:, None] - ax[None, k:k + 256]) ** 2 + (qy[:, None] - ay[None, k:k + 256]) ** 2
            dmin = np.minimum(dmin, d2.min(axis=1))
    if obstacles is not None and len(obstacles[0]):
        ox, oy = np.asarray(obstacles[0]), np.asarray(obstacles[1])
        blocked = np.zeros(qx.size, bool)
        for k in range(0, ox.size, 256):
            d2 = (qx[:, None] - ox[None, k:k + 256]) ** 2 + (qy[:, None] - oy[None, k:k + 256]) ** 2
            blocked |= d2.min(axis=1) < (2 * radius) ** 2 * (1 - 1e-9)
        dmin[blocked] = -1.0
    extra_x, extra_y = [], []
    reach2 = (radius + 0.5 * pixel_size) ** 2  # a pixel centre within half a pixel is covered
    for q in range(qx.size):
        if dmin[q] > reach2:
            extra_x.append(qx[q])
            extra_y.append(qy[q])
            dmin = np.minimum(dmin, (qx - qx[q]) ** 2 + (qy - qy[q]) ** 2)
    xs.append(np.array(extra_x))
    ys.append(np.array(extra_y))
    return np.concatenate(xs), np.concatenate(ys)


def cluster_properties(x, y, r, density, rule="union", resolution=0.05):
    """Mass, moment of inertia about z through the centroid, and centroid of a rigid cluster.

    Parameters
    ----------
    x, y, r : (K,) array_like
        Member sphere centres and radii (m); spheres are 3-D, centres in one plane.
    density : float
        kg/m^3.
    rule : {"union", "yade_sum"}
        ``union``: the union of the spheres integrated on a grid of spacing
        ``resolution * min(r)``; ``yade_sum``: sum over members, ``m_i = rho 4/3 pi r_i^3``,
        ``I = sum(2/5 m_i r_i^2 + m_i |rho_i|^2)`` (YADE's clump rule).
    resolution : float
        Grid spacing of the union integration as a fraction of the smallest radius.

    Returns
    -------
    mass, inertia, cx, cy : float
        kg, kg m^2, m, m.
    """
    x = np.ascontiguousarray(x, float)
    y = np.ascontiguousarray(y, float)
    r = np.ascontiguousarray(r, float)
    if rule == "yade_sum":
        m = density * 4.0 / 3.0 * np.pi * r**3
        mass = m.sum()
        cx = np.sum(m * x) / mass
        cy = np.sum(m * y) / mass
        inertia = np.sum(0.4 * m * r**2 + m * ((x - cx) ** 2 + (y - cy) ** 2))
        return float(mass), float(inertia), float(cx), float(cy)
    if rule != "union":
        raise ValueError(f"unknown mass rule {rule!r}; use one of {MASS_RULES}")
    vol, sx, sy, s2 = union_moments(x, y, r, resolution * r.min())
    cxr, cyr = sx / vol, sy / vol
    inertia = density * (s2 - vol * (cxr**2 + cyr**2))
    return float(density * vol), float(inertia), float(cxr + x[0]), float(cyr + y[0])
