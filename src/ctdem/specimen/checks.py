"""Checks on a packing before it becomes a specimen: memory, coincident centres, plausibility.

A packing made elsewhere (``ctdem import``) comes with no guarantee of units or cleanliness:

- **memory**: the spheres, the loading bodies and the cell grid of the contact search are
  predicted (:data:`ctdem.pack.footprint.BYTES_PER_SPHERE` a sphere) and a specimen that
  would not fit is refused (:func:`ctdem.memory.check_fits`); ``ctdem cut`` predicts from
  the assembly's sphere count before it reads the arrays;
- **coincident centres**: two spheres at one centre have no contact normal (the solver
  would divide by zero): always refused;
- **implausible size** (refused unless ``allow_implausible``): a disc wider than
  :data:`MAX_DIAMETER_M` (coordinates written in millimetres read as metres make a
  20 m disc of a 20 mm one), or a sphere larger than :data:`MAX_RADIUS_FRACTION` of D;
- **disconnected bodies** (refused unless ``allow_implausible``): spheres farther than
  :data:`CONNECT_FACTOR` ``(r_i + r_j)`` from every sphere of the main body, a stray row
  of the CSV; they would fly off or sit unloaded and change D.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ctdem.errors import InputError
from ctdem.memory import check_fits
from ctdem.pack.footprint import BYTES_PER_CELL, BYTES_PER_SPHERE
from ctdem.pack.quality import contacts

__all__ = ["MAX_DIAMETER_M", "MAX_RADIUS_FRACTION", "CONNECT_FACTOR", "check_memory",
           "check_distinct_centres", "check_plausible", "check_connected"]

#: the largest plausible specimen diameter (m): the paper's largest disc is 0.29 m
MAX_DIAMETER_M = 1.0
#: the largest plausible sphere radius, as a fraction of the disc diameter
MAX_RADIUS_FRACTION = 0.25
#: spheres closer than this times (r_i + r_j) belong to one body in the connectivity check
CONNECT_FACTOR = 1.5
#: centres closer than this fraction of the smaller radius are one centre
COINCIDENT_FRACTION = 1e-6

_OVERRIDE = "pass --allow-implausible to import it as it is"


def check_memory(n_spheres: int, extent_m: float, cell_m: float, source, field: str) -> None:
    """Refuse a specimen of ``n_spheres`` in a field ``extent_m`` wide that would not fit.

    ``cell_m`` is the cell size of the contact search (its grid covers the field).
    """
    cells = (extent_m / max(cell_m, 1e-12) + 2) ** 2
    check_fits(n_spheres * BYTES_PER_SPHERE + cells * BYTES_PER_CELL, source=source,
               field=field, what=f"{n_spheres} spheres over {extent_m:.4g} m",
               fix="check the units (m) and the size of the packing")


def check_distinct_centres(x, y, r, source) -> None:
    """Refuse two spheres whose centres coincide (within 1e-6 of the smaller radius)."""
    order = np.lexsort((y, x))
    dx, dy = np.diff(x[order]), np.diff(y[order])
    close = np.hypot(dx, dy) <= COINCIDENT_FRACTION * np.minimum(r[order][1:], r[order][:-1])
    if close.any():
        k = int(np.argmax(close))
        a, b = sorted((int(order[k]), int(order[k + 1])))
        raise InputError(source, "x_m, y_m", f"data rows {a + 1} and {b + 1} have the same "
                         f"centre ({x[a]:.6g}, {y[a]:.6g}) m",
                         "remove the duplicate sphere")


def check_plausible(diameter_m: float, r_body, source, *, allow: bool = False) -> None:
    """Refuse a sphere larger than a quarter of D or a disc wider than 1 m (unless ``allow``)."""
    if allow:
        return
    r_max = float(np.max(r_body))  # first: one huge sphere also makes D huge
    if r_max > MAX_RADIUS_FRACTION * diameter_m:
        raise InputError(source, "r_m", f"a sphere of r = {r_max * 1e3:.4g} mm in a disc of "
                         f"D = {diameter_m * 1e3:.4g} mm", "check that row, or " + _OVERRIDE)
    if diameter_m > MAX_DIAMETER_M:
        raise InputError(source, "x_m, y_m, r_m", f"the disc is D = {diameter_m * 1e3:,.0f} mm "
                         "across: coordinates in millimetres, not metres?",
                         "write every length in metres, or " + _OVERRIDE)


def check_connected(x, y, r, source, *, rows=None, allow: bool = False) -> None:
    """Refuse spheres that are not connected to the main body (unless ``allow``).

    ``rows`` are the data rows (0-based) of the spheres, for the message (default their
    order).
    """
    if allow or x.size < 2:
        return
    rows = np.arange(x.size) if rows is None else np.asarray(rows)
    i, j, _ = contacts(x, y, r, CONNECT_FACTOR)
    graph = coo_matrix((np.ones(i.size), (i, j)), shape=(x.size, x.size))
    _, label = connected_components(graph, directed=False)
    main = np.argmax(np.bincount(label))
    stray = np.flatnonzero(label != main)
    if stray.size:
        body = label == main
        far = stray[np.argmax(np.hypot(x[stray] - np.median(x[body]),
                                       y[stray] - np.median(y[body])))]
        raise InputError(source, "x_m, y_m", f"{stray.size} of {x.size} spheres are not "
                         f"connected to the main body (data row {int(rows[far]) + 1} at "
                         f"({x[far]:.4g}, {y[far]:.4g}) m)", "remove them, or " + _OVERRIDE)
