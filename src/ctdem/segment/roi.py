"""The specimen region of a CT slice: what lies outside it is labelled ``PHASE_OUTSIDE``, not void.

Air around a cylinder, the reconstruction's corners and a rebar hole are dark like voids
but are not part of the material.  ``auto`` takes every dark connected region (below the
void | matrix threshold) whose equivalent diameter is at least ``outside_min_diameter_mm``
as outside: macro-voids in concrete are millimetres across, the air around a specimen or a
rebar hole is centimetres.  A crop of material (no large dark region) is all specimen, so
the detector never eats material; nor does a large dark patch of matrix (a strong bias on
a slice without voids): a region counts as air only if its median lies in the lower half
between the slice's darkest level (0.5th percentile) and the threshold.  ``circle`` and
``mask`` take the region from the configuration; ``none`` keeps the whole image.

Air of grey exactly 0
---------------------
Many reconstructions and normalisations set the air (around the cylinder, in a rebar hole)
to exactly 0.  A histogram whose darkest class is one spike at 0 has no void peak, and the
threshold that Otsu and the midpoints find sits at the spike itself, so ``image < threshold``
misses it (after the median filter the spike lies a rounding error above or below 0).
``auto`` therefore also takes, on the image as read, every 8-connected region of grey
exactly 0 of at least ``outside_min_diameter_mm`` as outside, when 0 is the slice's darkest
level (its 0.5th percentile is not below 0: a scale such as Hounsfield units, where 0 is a
mid grey, is left alone).  With thresholds given (``segment.thresholds``) the dark regions
are those below the given void | matrix threshold, taken on the denoised image before the
bias correction (the air is far below it); without, below
:func:`~ctdem.segment.classify.dark_threshold`.  Both paths then apply the same rule.
"""

from __future__ import annotations

import logging

import numpy as np
from scipy import ndimage

from ctdem.errors import InputError
from ctdem.segment.classify import EIGHT_CONNECTED

__all__ = ["specimen_region", "region_of_classes"]

logger = logging.getLogger(__name__)



def specimen_region(image: np.ndarray, pixel_size_mm: float, mode: str, dark_threshold: float,
                    outside_min_diameter_mm: float, circle_mm=None, mask_path=None,
                    source="config", raw=None) -> np.ndarray:
    """Boolean mask of the specimen.

    Parameters
    ----------
    image : (M, N) ndarray
        The denoised grey image.
    pixel_size_mm : float
    mode : {"auto", "none", "circle", "mask"}
    dark_threshold : float
        Grey value below which a pixel is air or void (``auto``).
    outside_min_diameter_mm : float
        Dark regions of at least this equivalent diameter are outside (``auto``).
    circle_mm : sequence of 3 float, optional
        ``(x_mm, y_mm, radius_mm)`` of the specimen disc, x to the right and y up from the
        image's lower-left corner (``circle``).
    mask_path : path-like, optional
        An image of the same shape, non-zero inside the specimen (``mask``).
    source : str
        Where the settings came from, for error messages.
    raw : (M, N) ndarray, optional
        The image as read, before denoising: its large regions of grey exactly 0 are
        outside (``auto``; see the module notes).

    Returns
    -------
    (M, N) ndarray of bool
        True inside the specimen.
    """
    rows, cols = image.shape
    if mode == "none":
        return np.ones(image.shape, bool)
    if mode == "circle":
        if circle_mm is None or len(circle_mm) != 3:
            raise InputError(source, "segment.roi_circle_mm", "roi is 'circle' but no circle given",
                             "set roi_circle_mm: [x_mm, y_mm, radius_mm]")
        x0, y0, radius = (float(v) for v in circle_mm)
        rr, cc = np.mgrid[0:rows, 0:cols]
        x = (cc + 0.5) * pixel_size_mm
        y = (rows - rr - 0.5) * pixel_size_mm
        return (x - x0) ** 2 + (y - y0) ** 2 <= radius ** 2
    if mode == "mask":
        from ctdem.formats.image import read_image

        if not mask_path:
            raise InputError(source, "segment.roi_mask", "roi is 'mask' but no mask file given",
                             "set roi_mask: path/to/mask.png")
        mask, _ = read_image(mask_path)
        if mask.shape != image.shape:
            raise InputError(mask_path, None, f"mask shape {mask.shape} differs from the image "
                             f"{image.shape}", "give a mask of the same size as the image")
        return mask != 0
    if mode != "auto":
        raise ValueError(f"unknown roi mode {mode!r}")
    region = ~_zero_air(raw, image.shape, pixel_size_mm, outside_min_diameter_mm)
    labels, outside = _large_regions(image < dark_threshold, pixel_size_mm,
                                     outside_min_diameter_mm)
    if outside is None:
        return region
    # Air is the darkest thing in the slice: a large region whose median is not in the lower
    # half between the slice's darkest level and the threshold is dark matrix, not air.
    candidates = np.flatnonzero(outside)
    if candidates.size:
        floor = float(np.percentile(image, 0.5))
        medians = np.atleast_1d(ndimage.median(image, labels, candidates))
        outside[candidates[medians > 0.5 * (floor + dark_threshold)]] = False
    region &= ~outside[labels]
    if not region.all():
        logger.info("specimen region: %.1f %% of the image is outside", 100.0 * (~region).mean())
    return region


def region_of_classes(void, pixel_size_mm, outside_min_diameter_mm) -> np.ndarray:
    """The specimen region of a classified slice (``auto``): void regions of at least
    ``outside_min_diameter_mm`` are air around the specimen or a hole, not voids.

    Parameters
    ----------
    void : (M, N) ndarray of bool
        The pixels classified void.
    pixel_size_mm, outside_min_diameter_mm : float

    Returns
    -------
    (M, N) ndarray of bool
        True inside the specimen.
    """
    labels, outside = _large_regions(void, pixel_size_mm, outside_min_diameter_mm)
    if outside is None:
        return np.ones(void.shape, bool)
    return ~outside[labels]


def _zero_air(raw, shape, pixel_size_mm, min_diameter_mm) -> np.ndarray:
    """The regions of grey exactly 0 at least ``min_diameter_mm`` across, where 0 is the
    darkest level of ``raw`` (all False, of ``shape``, otherwise or without ``raw``)."""
    zero = np.zeros(shape, bool) if raw is None else np.asarray(raw) == 0
    if not zero.any() or np.percentile(raw, 0.5) < 0:
        return np.zeros(shape, bool)
    labels, large = _large_regions(zero, pixel_size_mm, min_diameter_mm)
    return large[labels]


def _large_regions(dark, pixel_size_mm, min_diameter_mm):
    """The 8-connected regions of ``dark`` and which are at least ``min_diameter_mm`` across
    (equivalent diameter; label 0 never): ``(labels, is_large)``, ``is_large`` None when
    there is no region."""
    labels, n = ndimage.label(dark, structure=EIGHT_CONNECTED)
    if n == 0:
        return labels, None
    area = np.bincount(labels.ravel())
    large = area >= np.pi / 4.0 * (min_diameter_mm / pixel_size_mm) ** 2
    large[0] = False
    return labels, large
