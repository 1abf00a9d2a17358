"""The loading bodies of the disc and the rod seats.

:data:`LOADING_BODIES` is the registry of loading bodies: each entry says which spheres make
the body for a disc of diameter D (offsets along x and y, radii), whether the poles are
seated under it, whether its spheres bed into the disc's surface (a bearing strip) and its
default stiffness; adding a body is one entry (and, when its contact is not the
sphere-sphere law of the solver, that contact's kernel).  :func:`add_loading` places the
chosen body just touching the disc at the top and the bottom; :func:`seat_rods` trims the
poles so that a rod sits on a firm sphere; :func:`rod_contacts` counts the spheres a loader
touches.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ctdem.codes import PHASE_LOAD
from ctdem.errors import InputError
from ctdem.formats.assembly import Assembly
from ctdem.specimen.cut import body_graph, clean_disc, subset_assembly

__all__ = ["JAW_CONTACT_DEG", "JAW_RADIUS_FRACTION", "STRIP_THICKNESS_FRACTION",
           "STRIP_WIDTH_FRACTION", "LoadingBody", "LOADING_BODIES", "add_loading",
           "bed_strip", "jaw_geometry", "rod_contacts", "seat_rods"]


JAW_RADIUS_FRACTION = 1.5  # ISRM suggested method (1978): jaw radius 1.5 R
JAW_CONTACT_DEG = 10.0  # ISRM suggested method: the jaw bears on ~10 degrees of the disc
STRIP_WIDTH_FRACTION = 0.25  # b / D of a bearing strip: the narrowest that split the sample's
# discs in the centre (BENCHMARKS.md, loading); ASTM C496 has 1/6, EN 12390-6 1/15
STRIP_THICKNESS_FRACTION = 4.0 / 150.0  # EN 12390-6: 4 mm thick strips on a 150 mm cylinder


def _rod_spheres(diameter, *, rod_radius=None, **_):
    """One stiff sphere of radius ``rod_radius`` (default 5 D, as the YADE reference)."""
    return np.zeros(1), np.zeros(1), np.array([rod_radius if rod_radius else 5.0 * diameter])


def _plate_spheres(diameter, *, plate_width=None, plate_sphere_radius=0.5e-3, **_):
    """A row of touching spheres of radius ``plate_sphere_radius`` over the width b (D/6)."""
    b = plate_width if plate_width else diameter / 6
    rp = plate_sphere_radius
    count = max(int(np.ceil((b - 2 * rp) / (2 * rp))) + 1, 1)
    xs = np.linspace(-b / 2 + rp, b / 2 - rp, count) if count > 1 else np.zeros(1)
    return xs, np.zeros(xs.size), np.full(xs.size, rp)


def _strip_spheres(diameter, *, strip_width=None, plate_sphere_radius=0.5e-3, **_):
    """A row of touching spheres of radius ``plate_sphere_radius`` over the strip width b."""
    return _plate_spheres(diameter, plate_width=strip_width if strip_width else
                          STRIP_WIDTH_FRACTION * diameter, plate_sphere_radius=plate_sphere_radius)


def jaw_geometry(diameter, jaw_radius_fraction=JAW_RADIUS_FRACTION,
                 jaw_contact_deg=JAW_CONTACT_DEG):
    """The ISRM jaw's inner radius and the width of its contact with a disc of ``diameter``.

    The jaw's inner surface is a circle of radius ``R_j = jaw_radius_fraction R`` (R = D/2)
    touching the disc at its pole from outside, so its centre lies on the loaded diameter
    ``R_j - R`` beyond the disc centre on the far side from the jaw (the top jaw's centre at
    ``y = R - R_j``, the bottom one's at ``y = R_j - R``).  The jaw spans the chord of the arc
    of ``jaw_contact_deg`` of the disc's circumference, ``w = 2 R sin(jaw_contact_deg / 2)``.

    Returns
    -------
    jaw_radius_m, contact_width_m : float
    """
    radius = 0.5 * diameter
    return jaw_radius_fraction * radius, 2 * radius * np.sin(np.radians(jaw_contact_deg) / 2)


def _jaw_spheres(diameter, *, jaw_radius_fraction=JAW_RADIUS_FRACTION,
                 jaw_contact_deg=JAW_CONTACT_DEG, jaw_sphere_radius=0.5e-3, **_):
    """A row of touching spheres on the arc of a curved jaw (ISRM suggested method).

    The centres lie on a circle of radius ``R_j + r_s`` about the jaw's centre, evenly in angle,
    an odd number of them so that one sits on the loaded diameter: the row's inner envelope is
    the jaw's circle of radius R_j.  Like a plate's, the row spans the contact width w over its
    spheres' outer edges (end centres at ``x = +-(w/2 - r_s)``); neighbours at most touch.
    Offsets are of the top jaw, measured from the middle sphere (``y <= 0``: the row bends
    towards the disc).
    """
    jaw_radius, width = jaw_geometry(diameter, jaw_radius_fraction, jaw_contact_deg)
    rs = jaw_sphere_radius
    arc_radius = jaw_radius + rs
    half_angle = np.arcsin(max(width / 2 - rs, 0.0) / arc_radius)
    step_max = 2 * np.arcsin(min(rs / arc_radius, 1.0))  # chord 2 r_s: neighbours touch
    count = int(np.ceil(2 * half_angle / step_max)) + 1
    count += 1 - count % 2  # odd: a sphere on the loaded diameter
    angles = np.linspace(-half_angle, half_angle, count)
    return (arc_radius * np.sin(angles), arc_radius * (np.cos(angles) - 1.0),
            np.full(count, rs))


@dataclass(frozen=True)
class LoadingBody:
    """A kind of loading body.

    Attributes
    ----------
    name : str
        Its value of ``specimen.loading``.
    spheres : callable
        ``spheres(diameter_m, **options) -> (x_offsets_m, y_offsets_m, radii_m)``: the top
        body's spheres, centred on the loaded diameter, y offsets from a common height that
        :func:`add_loading` sets (zero for a flat row; the bottom body is the mirror image);
        options: ``rod_radius``, ``plate_width``, ``strip_width``, ``plate_sphere_radius``,
        ``jaw_sphere_radius`` (m), ``jaw_radius_fraction`` (of R), ``jaw_contact_deg``.
    seated : bool
        Whether the poles are trimmed so the body bears on a firm sphere (:func:`seat_rods`).
    bedded : bool
        Whether each sphere of the body is lowered onto the disc on its own, by at most the
        body's thickness (:func:`bed_strip`): a soft bearing strip that has taken the shape
        of the disc's surface, so that the load spreads over its width from the first step.
    stiffness_factor : float
        Its E over the matrix E when ``specimen.stiffness_factor`` is not given.
    """

    name: str
    spheres: Callable
    seated: bool
    bedded: bool = False
    stiffness_factor: float = 10.0


LOADING_BODIES = {body.name: body for body in (
    LoadingBody("rod", _rod_spheres, seated=True),  # the paper's stiff rod, Sect. 4
    LoadingBody("plates", _plate_spheres, seated=False),  # plates of width b, Sect. 8
    LoadingBody("jaws", _jaw_spheres, seated=False),  # ISRM curved jaws, radius 1.5 R
    # bearing strips (EN 12390-6, ASTM C496): a soft layer bedded on the disc, as stiff as
    # the matrix (hardboard and plywood are 3-10 GPa, the matrix bonds 15 GPa)
    LoadingBody("strips", _strip_spheres, seated=False, bedded=True, stiffness_factor=1.0),
)}


def _touching_height(x, y, r, xs, rs, top=True, ys=None):
    """Height of a row of spheres that just touches the disc.

    The row's spheres have centres ``(xs, height + ys)`` for the top body and
    ``(xs, height - ys)`` for the bottom one (``ys`` the top body's y offsets, default 0).
    """
    best = -np.inf
    sign = 1.0 if top else -1.0
    ys = np.zeros(len(xs)) if ys is None else ys
    for xk, yk, rk in zip(xs, ys, rs):
        reach = r + rk
        dx = x - xk
        near = np.abs(dx) < reach
        if near.any():
            h = sign * y[near] + np.sqrt(reach[near] ** 2 - dx[near] ** 2) - yk
            best = max(best, float(h.max()))
    return sign * best


def bed_strip(asm: Assembly, xs, rs, row_height, thickness, top=True):
    """Heights of a bearing strip's spheres, each lowered onto the disc on its own.

    A soft strip pressed on a curved, rough disc takes the shape of its surface: each sphere
    of the row (centres ``xs``, radii ``rs``, the row first touching the disc at
    ``row_height``) sinks until it touches the disc, by at most ``thickness`` (the strip
    fills a hollow no deeper than it is thick; a sphere over a deeper hollow stays at that
    depth, clear of the disc).  On a smooth disc of radius R the centres lie on the circle
    of radius R + r about its centre: ``y = +-sqrt((R + r)^2 - x^2)``.

    Parameters
    ----------
    asm : Assembly
        The disc, centred at (0, 0).
    xs, rs : (K,) ndarray
        m.
    row_height : float
        m, the centre height of the flat row that just touches the disc
        (:func:`_touching_height`).
    thickness : float
        m, the deepest a sphere sinks below ``row_height``.
    top : bool
        The top strip (spheres sink downwards) or the bottom one.

    Returns
    -------
    (K,) ndarray
        Centre heights, m.
    """
    sign = 1.0 if top else -1.0
    heights = np.empty(len(xs))
    for k, (xk, rk) in enumerate(zip(xs, rs)):
        own = _touching_height(asm.x, asm.y, asm.r, np.array([xk]), np.array([rk]), top)
        sink = sign * (row_height - own) if np.isfinite(own) else np.inf
        heights[k] = row_height - sign * min(max(sink, 0.0), thickness)
    return heights


def add_loading(asm: Assembly, diameter, kind="rod", rod_radius=None, plate_width=None,
                plate_sphere_radius=0.5e-3, jaw_radius_fraction=JAW_RADIUS_FRACTION,
                jaw_contact_deg=JAW_CONTACT_DEG, jaw_sphere_radius=None, strip_width=None,
                strip_thickness=None):
    """Append the loading bodies, each placed so that it just touches the disc.

    Parameters
    ----------
    asm : Assembly
        The disc, centred at (0, 0).
    diameter : float
        m.
    kind : str
        A key of :data:`LOADING_BODIES`.
    rod_radius, plate_width, plate_sphere_radius : float
        m; see :data:`LOADING_BODIES`.
    jaw_radius_fraction, jaw_contact_deg : float
        The jaw's radius over R and the arc of the disc it spans (degrees).
    jaw_sphere_radius : float, optional
        m; default ``plate_sphere_radius``.
    strip_width, strip_thickness : float, optional
        m, a bearing strip's width b and thickness t; default ``STRIP_WIDTH_FRACTION`` and
        ``STRIP_THICKNESS_FRACTION`` of D.

    Returns
    -------
    asm : Assembly
        With the loading spheres appended (phase 3, cluster -1).
    top, bottom : (K,) int64 ndarray
        Their particle ids.
    """
    if kind not in LOADING_BODIES:
        raise InputError(None, "specimen.loading", f"unknown loading body {kind!r}",
                         "use one of " + ", ".join(sorted(LOADING_BODIES)))
    xs, ys, rk = LOADING_BODIES[kind].spheres(
        diameter, rod_radius=rod_radius, plate_width=plate_width,
        plate_sphere_radius=plate_sphere_radius, jaw_radius_fraction=jaw_radius_fraction,
        jaw_contact_deg=jaw_contact_deg, strip_width=strip_width,
        jaw_sphere_radius=plate_sphere_radius if jaw_sphere_radius is None else jaw_sphere_radius)
    y_top = _touching_height(asm.x, asm.y, asm.r, xs, rk, top=True, ys=ys)
    y_bot = _touching_height(asm.x, asm.y, asm.r, xs, rk, top=False, ys=ys)
    if LOADING_BODIES[kind].bedded:
        t = strip_thickness if strip_thickness else STRIP_THICKNESS_FRACTION * diameter
        top_y = bed_strip(asm, xs, rk, y_top, t, top=True)
        bottom_y = bed_strip(asm, xs, rk, y_bot, t, top=False)
    else:
        top_y, bottom_y = y_top + ys, y_bot - ys
    n = asm.n
    k = xs.size
    out = Assembly(np.concatenate([asm.x, xs, xs]),
                   np.concatenate([asm.y, top_y, bottom_y]),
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
                _, _, _, i, j = body_graph(state, tolerance)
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
            state, _ = clean_disc(subset_assembly(state, keep), min_cluster_members, min_bonds,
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
