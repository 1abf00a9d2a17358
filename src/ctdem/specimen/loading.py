"""The loading bodies of the disc and the rod seats.

:data:`LOADING_BODIES` is the registry of loading bodies: each entry says which spheres make
the body for a disc of diameter D (offsets along x and radii) and whether the poles are
seated under it; adding a body is one entry (and, when its contact is not the sphere-sphere
law of the solver, that contact's kernel).  :func:`add_loading` places the chosen body just
touching the disc at the top and the bottom; :func:`seat_rods` trims the poles so that a rod
sits on a firm sphere; :func:`rod_contacts` counts the spheres a loader touches.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ctdem.codes import PHASE_LOAD
from ctdem.errors import InputError
from ctdem.formats.assembly import Assembly
from ctdem.specimen.cut import body_graph, clean_disc, subset_assembly

__all__ = ["LoadingBody", "LOADING_BODIES", "add_loading", "rod_contacts", "seat_rods"]


def _rod_spheres(diameter, *, rod_radius=None, **_):
    """One stiff sphere of radius ``rod_radius`` (default 5 D, as the YADE reference)."""
    return np.zeros(1), np.array([rod_radius if rod_radius else 5.0 * diameter])


def _plate_spheres(diameter, *, plate_width=None, plate_sphere_radius=0.5e-3, **_):
    """A row of touching spheres of radius ``plate_sphere_radius`` over the width b (D/6)."""
    b = plate_width if plate_width else diameter / 6
    rp = plate_sphere_radius
    count = max(int(np.ceil((b - 2 * rp) / (2 * rp))) + 1, 1)
    xs = np.linspace(-b / 2 + rp, b / 2 - rp, count) if count > 1 else np.zeros(1)
    return xs, np.full(xs.size, rp)


@dataclass(frozen=True)
class LoadingBody:
    """A kind of loading body.

    Attributes
    ----------
    name : str
        Its value of ``specimen.loading``.
    spheres : callable
        ``spheres(diameter_m, **options) -> (x_offsets_m, radii_m)``: the body's spheres,
        centred on the loaded diameter (options: ``rod_radius``, ``plate_width``,
        ``plate_sphere_radius``, in m).
    seated : bool
        Whether the poles are trimmed so the body bears on a firm sphere (:func:`seat_rods`).
    """

    name: str
    spheres: Callable
    seated: bool


LOADING_BODIES = {body.name: body for body in (
    LoadingBody("rod", _rod_spheres, seated=True),  # the paper's stiff rod, Sect. 4
    LoadingBody("plates", _plate_spheres, seated=False),  # plates of width b, Sect. 8
)}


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
    if kind not in LOADING_BODIES:
        raise InputError(None, "specimen.loading", f"unknown loading body {kind!r}",
                         "use one of " + ", ".join(sorted(LOADING_BODIES)))
    xs, rk = LOADING_BODIES[kind].spheres(diameter, rod_radius=rod_radius,
                                          plate_width=plate_width,
                                          plate_sphere_radius=plate_sphere_radius)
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
