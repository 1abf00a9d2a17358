"""Grading (sieve) curves: size classes, the radii drawn from them, the grading achieved.

A grading is a list of classes ``{d_min_mm, d_max_mm, percent}``: the share of the solid
area (the volume of a single layer) held by spheres of diameter in ``[d_min, d_max)``.
Inside a class the sieve curve is linear in d, i.e. every diameter carries the same area,
so the number density is proportional to d^-2 and ``1/d`` is uniform between the bounds.
"""

from __future__ import annotations

import logging

import numpy as np

from ctdem.errors import InputError

__all__ = ["Grading", "parse_grading", "clipped", "achieved_shares", "class_of"]

log = logging.getLogger(__name__)


class Grading:
    """Size classes of a grading.

    Parameters
    ----------
    d_min, d_max : (C,) ndarray
        Class bounds in m, increasing, not overlapping.
    share : (C,) ndarray
        Area share of each class, summing to 1.
    """

    def __init__(self, d_min, d_max, share):
        self.d_min = np.asarray(d_min, float)
        self.d_max = np.asarray(d_max, float)
        self.share = np.asarray(share, float)

    def __len__(self):
        return self.share.size

    @property
    def mean_area(self) -> np.ndarray:
        """Mean disc area of each class (m^2): pi/4 d_min d_max for the d^-2 number density."""
        return np.pi / 4 * self.d_min * self.d_max

    def number_per_area(self, solid_fraction: float) -> float:
        """Expected spheres per m^2 of domain at a given solid area fraction."""
        return float(solid_fraction * np.sum(self.share / self.mean_area))

    def draw(self, area_m2: float, rng: np.random.Generator, margin: float = 1.3):
        """Radii of each class, enough to cover ``margin * area_m2`` at the class shares.

        Returns
        -------
        list of (K_c,) ndarray
            Radii (m) of class c in the order they are to be used.
        """
        out = []
        for lo, hi, share, mean in zip(self.d_min, self.d_max, self.share, self.mean_area):
            count = int(np.ceil(margin * area_m2 * share / mean)) + 8
            inv = rng.uniform(1.0 / hi, 1.0 / lo, size=count)
            out.append(0.5 / inv)
        return out


def parse_grading(classes, source, field) -> Grading:
    """Check a grading from the configuration and return it in SI.

    Parameters
    ----------
    classes : list of mapping
        ``{d_min_mm, d_max_mm, percent}`` per class.
    source : path-like or str
        Where the configuration came from (for the error message).
    field : str
        The configuration key (``pack.matrix_grading``).

    Raises
    ------
    InputError
        When the classes are empty, overlap, have ``d_min >= d_max``, or their percentages
        do not sum to 100 (within 0.5).
    """
    if not classes:
        raise InputError(source, field, "no size classes", "give at least one class")
    rows = sorted(classes, key=lambda c: c["d_min_mm"])
    lo = np.array([c["d_min_mm"] for c in rows], float) * 1e-3
    hi = np.array([c["d_max_mm"] for c in rows], float) * 1e-3
    pct = np.array([c["percent"] for c in rows], float)
    if np.any(lo >= hi):
        raise InputError(source, field, "a class has d_min_mm >= d_max_mm",
                         "give each class d_min_mm < d_max_mm")
    if np.any(lo[1:] < hi[:-1] - 1e-12):
        raise InputError(source, field, "size classes overlap", "make the classes disjoint")
    total = pct.sum()
    if abs(total - 100.0) > 0.5:
        raise InputError(source, field, f"percentages sum to {total:g} %, not 100 %",
                         "make the class percentages add up to 100")
    return Grading(lo, hi, pct / total)


def clipped(grading: Grading, d_min=0.0, d_max=np.inf, source="config", field="grading"
            ) -> Grading:
    """The grading without its diameters below ``d_min`` and above ``d_max`` (m).

    Classes wholly outside ``[d_min, d_max]`` are dropped, a class straddling a bound is cut
    at it with its share, and the shares are renormalised to 1 (the coarse grading of a
    graded pack, ``pack.graded.outside_d_min_mm``).

    Parameters
    ----------
    grading : Grading
        The full grading.
    d_min, d_max : float
        Diameters kept (m).
    source, field : str
        Where the bounds came from (for the error message).

    Raises
    ------
    InputError
        When no class with a share is left.
    """
    keep = (grading.d_max > d_min * (1 + 1e-12)) & (grading.d_min < d_max * (1 - 1e-12))
    share = grading.share[keep]
    if not keep.any() or share.sum() <= 0:
        raise InputError(source, field, f"no class of the grading "
                         f"({1e3 * grading.d_min.min():g}-{1e3 * grading.d_max.max():g} mm) "
                         f"lies between {1e3 * d_min:g} and {1e3 * d_max:g} mm",
                         "give a diameter inside the grading's range")
    return Grading(np.maximum(grading.d_min[keep], d_min),
                   np.minimum(grading.d_max[keep], d_max), share / share.sum())


def class_of(diameter, grading: Grading) -> np.ndarray:
    """Index of the class each diameter falls in (-1 outside every class)."""
    d = np.asarray(diameter, float)
    out = -np.ones(d.shape, np.int64)
    for c, (lo, hi) in enumerate(zip(grading.d_min, grading.d_max)):
        upper = d <= hi * (1 + 1e-9) if c == len(grading) - 1 else d < hi
        out[(d >= lo * (1 - 1e-9)) & upper] = c
    return out


def achieved_shares(radius, grading: Grading) -> np.ndarray:
    """Area share of each class among the given spheres (same basis as the request)."""
    r = np.asarray(radius, float)
    cls = class_of(2 * r, grading)
    area = np.array([np.sum(r[cls == c] ** 2) for c in range(len(grading))])
    total = area.sum()
    return area / total if total > 0 else area
