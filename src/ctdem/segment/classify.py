"""Classification of a corrected CT slice: thresholds, cleaning, grain splitting, size filters.

Thresholds
----------
Three-class Otsu (``skimage.filters.threshold_multiotsu``) on a histogram of the specimen's
pixels (``bins`` bins between the 0.05 and 99.95 percentiles, so a 16-bit slice costs a
histogram, not 65536 bins).  With ``method="otsu_midpoint"`` (the default) each threshold is
then moved to the midpoint between the histogram modes of the two classes it separates.
Otsu minimises the within-class variance, which shifts a threshold towards the smaller class
when the classes differ in size (voids are a few per cent of a slice); the midpoint of the
two plateau values is where a blurred step edge crosses half height, so it puts every
boundary where it physically is, whatever the class sizes.

Cleaning and splitting
----------------------
Each phase mask is opened with a disc (removes one- or two-pixel speckle and bridges) and
its holes below the phase's minimum size are filled.  Touching aggregates are split by a
watershed of the negated distance transform, seeded at the h-maxima of the distance (one
seed per grain: a neck narrower than the grains by ``split_depth`` is cut).  Fragments
smaller than the minimum aggregate are merged back into the neighbour they share the
longest border with, so a split never turns part of a grain into matrix.  Finally
aggregates with an equivalent diameter below ``min_aggregate_diameter`` and voids below
``min_void_diameter`` become matrix.
"""

from __future__ import annotations

import cv2
import numpy as np
from scipy import ndimage
from skimage.filters import threshold_multiotsu

__all__ = ["thresholds", "dark_threshold", "NoAggregatePeak", "equivalent_diameter",
           "clean_mask", "size_filter", "relabel", "EIGHT_CONNECTED"]


EIGHT_CONNECTED = np.ones((3, 3), bool)
"""The structuring element of 8-connectivity: the segment's objects touch by corners too."""


def thresholds(values: np.ndarray, bins: int = 256, method: str = "otsu_midpoint",
               require_peaks: bool = False):
    """The two grey-value thresholds void | matrix | aggregate.

    Parameters
    ----------
    values : (K,) ndarray
        Grey values of the specimen's pixels.
    bins : int
        Histogram bins.
    method : {"otsu_midpoint", "otsu"}
        See the module notes.  When the void class shows no peak of its own, separated from
        the matrix peak by a valley below half its height (few or no voids), the classes are
        matrix | aggregate by two-class Otsu, and the void | matrix threshold is the lower of
        the matrix peak's foot (where the smoothed histogram falls below 2 % of the peak, or
        its valley) and the midpoint between the darkest pixels (0.5th percentile) and the
        matrix peak: never a split of the matrix.
    require_peaks : bool
        Raise :class:`NoAggregatePeak` when the matrix and the aggregate classes do not each
        have a peak of their own (the solid shows one peak).

    Returns
    -------
    (t_void_matrix, t_matrix_aggregate) : tuple of float
    counts, edges : ndarray
        The histogram used (for figures).

    Raises
    ------
    ValueError
        If the values are all equal.
    NoAggregatePeak
        With ``require_peaks``, when no aggregate class is seen.
    """
    values = np.asarray(values, dtype=np.float64).ravel()
    lo, hi = np.percentile(values, [0.05, 99.95])
    if not hi > lo:
        lo, hi = float(values.min()), float(values.max())
    if not hi > lo:
        raise ValueError("the specimen's pixels are all the same grey value")
    counts, edges = np.histogram(values, bins=bins, range=(lo, hi))
    centres = 0.5 * (edges[1:] + edges[:-1])
    t1, t2 = (float(t) for t in threshold_multiotsu(hist=(counts, centres), classes=3))
    if method not in ("otsu_midpoint", "otsu"):
        raise ValueError(f"unknown threshold method {method!r}")
    smooth = ndimage.gaussian_filter1d(counts.astype(np.float64), sigma=max(1.0, bins / 128))
    k1, k2 = np.searchsorted(centres, [t1, t2])
    m0, m1, m2 = _peak(smooth, 0, k1), _peak(smooth, k1, k2), _peak(smooth, k2, bins)
    if not _separated(smooth, m0, m1):
        # no void class of its own: the three classes split the matrix.  Two classes
        # (matrix | aggregate) then, and voids are what is darker than the matrix peak's foot.
        t2 = float(threshold_multiotsu(hist=(counts, centres), classes=2)[0])
        k2 = int(np.searchsorted(centres, t2))
        m1, m2 = _peak(smooth, 0, k2), _peak(smooth, k2, bins)
        m0 = None
        if m1 is not None:
            # the lower of the matrix peak's foot and the half-height between the darkest
            # pixels (0.5th percentile: air, if there is any) and the matrix
            darkest = float(np.percentile(values, 0.5))
            t1 = min(float(centres[_foot(smooth, m1)]), 0.5 * (darkest + float(centres[m1])))
        else:
            t1 = float(edges[0])
    if require_peaks and (m1 is None or m2 is None):
        raise NoAggregatePeak("the histogram has no aggregate peak brighter than the matrix")
    if method == "otsu_midpoint" and m1 is not None:
        if m0 is not None:
            t1 = 0.5 * (centres[m0] + centres[m1])
        if m2 is not None:
            t2 = 0.5 * (centres[m1] + centres[m2])
    return (float(t1), float(t2)), counts, edges


def dark_threshold(values: np.ndarray, bins: int = 256, method: str = "otsu_midpoint") -> float:
    """A conservative air/void level for finding the specimen region.

    The lower of the void | matrix threshold and the foot of the dominant peak above it (where
    the smoothed histogram falls below 2 % of that peak, or the valley before the next peak
    down): on a slice without voids and with a
    strong bias, the three classes may split the matrix, and half a matrix must never be
    taken for the air around the specimen.
    """
    (t1, _), counts, edges = thresholds(values, bins, method)
    centres = 0.5 * (edges[1:] + edges[:-1])
    smooth = ndimage.gaussian_filter1d(counts.astype(np.float64), sigma=max(1.0, bins / 128))
    k1 = int(np.searchsorted(centres, t1))
    if k1 >= bins - 1:
        return t1
    peak = k1 + int(np.argmax(smooth[k1:]))
    return min(t1, float(centres[_foot(smooth, peak)]))


def _separated(smooth, a, b) -> bool:
    """Two peaks are two classes when the valley between them is below half the lower one."""
    if a is None or b is None:
        return False
    valley = smooth[a:b + 1].min()
    return bool(valley < 0.5 * min(smooth[a], smooth[b]))


def _foot(smooth, peak) -> int:
    """Walk down a peak's dark flank to its foot (2 % of the peak) or the valley before it."""
    low = k = peak
    while k > 0 and smooth[k] >= 0.02 * smooth[peak]:
        k -= 1
        if smooth[k] < smooth[low]:
            low = k
        elif smooth[low] < 0.5 * smooth[peak] and smooth[k] > 1.5 * smooth[low] + 1e-9:
            break  # rising again past a real valley: another class below
    return low


class NoAggregatePeak(ValueError):
    """The histogram shows no aggregate class (no peak above the matrix)."""


def _peak(smooth, start, stop):
    """Index of the highest bin in [start, stop) if it is a peak of its own, else None.

    A peak stands 10 % above the lowest point on each side of it within the range, and by
    more than three Poisson standard deviations of the higher of those two; a maximum that
    does not is the flank of a neighbouring class or counting noise.
    """
    if stop - start < 3:
        return None
    k = start + int(np.argmax(smooth[start:stop]))
    valley = max(smooth[start:k + 1].min(), smooth[k:stop].min())
    if smooth[k] <= 1.1 * valley or smooth[k] - valley <= 3.0 * np.sqrt(valley + 1.0):
        return None
    return k


def equivalent_diameter(area_px, pixel_size):
    """Diameter of the disc of the same area, in the unit of ``pixel_size``."""
    return np.sqrt(4.0 * np.asarray(area_px, dtype=np.float64) / np.pi) * pixel_size


def _disc(radius_px: int) -> np.ndarray:
    size = 2 * radius_px + 1
    return cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (size, size))


def clean_mask(mask: np.ndarray, opening_radius_px: int, max_hole_area_px: float) -> np.ndarray:
    """Open a binary mask with a disc and fill its holes smaller than ``max_hole_area_px``.

    Parameters
    ----------
    mask : (M, N) ndarray of bool
    opening_radius_px : int
        Radius of the opening disc; 0 skips the opening.
    max_hole_area_px : float
        Holes (background components not touching the border) of fewer pixels are filled.

    Returns
    -------
    (M, N) ndarray of bool
    """
    out = mask.astype(np.uint8)
    if opening_radius_px > 0:
        out = cv2.morphologyEx(out, cv2.MORPH_OPEN, _disc(opening_radius_px))
    out = out.astype(bool)
    if max_hole_area_px > 0:
        holes, n = ndimage.label(~out)  # 4-connected background
        if n:
            sizes = np.bincount(holes.ravel())
            border = np.unique(np.concatenate([holes[0], holes[-1], holes[:, 0], holes[:, -1]]))
            fill = sizes < max_hole_area_px
            fill[0] = False
            fill[border] = False
            out |= fill[holes]
    return out


def relabel(labels: np.ndarray) -> np.ndarray:
    """The labels present in ``labels`` renumbered 1..N in their order (0 stays 0), int32."""
    present = np.unique(labels)
    present = present[present > 0]
    lookup = np.zeros(int(labels.max()) + 1, np.int32)
    lookup[present] = np.arange(1, present.size + 1, dtype=np.int32)
    return lookup[labels]


def size_filter(labels: np.ndarray, min_area_px: float) -> np.ndarray:
    """Drop labels below ``min_area_px`` and renumber the rest 1..N."""
    area = np.bincount(labels.ravel())
    keep = area >= min_area_px
    keep[0] = False
    labels = np.where(keep[labels], labels, 0)
    return relabel(labels)
