"""Splitting touching aggregates: a watershed of the negated distance transform, seeded at
the h-maxima of the distance (one seed per grain: a neck narrower than the grains by
``split_depth`` is cut); fragments below the minimum aggregate merge back into the neighbour
they share the longest border with.
"""

from __future__ import annotations

import cv2
import numpy as np
from scipy import ndimage
from skimage.morphology import local_maxima, reconstruction
from skimage.segmentation import watershed

from ctdem.segment.classify import EIGHT_CONNECTED, relabel

__all__ = ["split_grains"]


def split_grains(mask: np.ndarray, split_depth_px: float, min_area_px: float) -> np.ndarray:
    """Label grains, splitting touching ones by a distance-transform watershed.

    Parameters
    ----------
    mask : (M, N) ndarray of bool
        The aggregate mask.
    split_depth_px : float
        h of the h-maxima seeds: a neck at least this much narrower (in distance-transform
        height) than both grains it joins is cut.  0 or less: no splitting (connected
        components).
    min_area_px : float
        Fragments below this area are merged back into their longest-bordering neighbour.

    Returns
    -------
    (M, N) ndarray of int32
        0 outside grains, 1..N one label per grain.
    """
    if split_depth_px <= 0:
        labels, _ = ndimage.label(mask, structure=EIGHT_CONNECTED)
        return labels.astype(np.int32)
    dist = cv2.distanceTransform(mask.astype(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    # Seeds are found on a grid coarse enough that the smallest grain is still ~16 px across
    # (the reconstruction costs O(N log N); a 2000 x 2000 slice at 0.03 mm needs no finer).
    factor = max(1, int(np.sqrt(4.0 * min_area_px / np.pi) // 16))
    if factor > 1:
        rows, cols = mask.shape
        small = cv2.resize(mask.astype(np.uint8), (max(cols // factor, 1), max(rows // factor, 1)),
                           interpolation=cv2.INTER_AREA) > 0
        coarse = cv2.distanceTransform(small.astype(np.uint8), cv2.DIST_L2,
                                       cv2.DIST_MASK_PRECISE)
        seeds = _h_maxima_markers(coarse, split_depth_px / factor)
        markers = cv2.resize(seeds.astype(np.int32).astype(np.float32), (cols, rows),
                             interpolation=cv2.INTER_NEAREST).astype(np.int32)
        markers[~mask] = 0
    else:
        markers = _h_maxima_markers(dist, split_depth_px)
    labels = watershed(-dist, markers, mask=mask)
    # Components without a seed (thinner than the depth) keep their own label.
    orphans, n_orphans = ndimage.label(mask & (labels == 0), structure=EIGHT_CONNECTED)
    if n_orphans:
        labels = np.where(orphans > 0, orphans + labels.max(), labels)
    labels = _merge_small(labels, min_area_px)
    return relabel(labels)


def _h_maxima_markers(dist: np.ndarray, h: float) -> np.ndarray:
    """One label per regional maximum of the h-maxima transform of ``dist``.

    The h-maxima transform is the reconstruction by dilation of ``dist - h`` under ``dist``;
    each dome of dynamic >= h becomes one flat, connected plateau of it, whose pixels are the
    seed.  (``skimage.morphology.h_maxima`` returns only the pixels where the residue reaches
    h, which falls apart into several seeds along the ridge of an elongated grain.)  The
    distance is quantised to 1/8 px so that plateaus are exactly flat.
    """
    q = np.rint(dist * 8.0).astype(np.int32)
    hq = max(int(round(h * 8.0)), 1)
    rec = reconstruction(np.maximum(q - hq, 0), q, method="dilation").astype(np.int32)
    tops = local_maxima(rec, connectivity=2, allow_borders=True) & (rec > 0)
    markers, _ = ndimage.label(tops, structure=EIGHT_CONNECTED)
    return markers


def _merge_small(labels: np.ndarray, min_area_px: float) -> np.ndarray:
    """Merge labels below ``min_area_px`` into the neighbour sharing the longest border."""
    for _ in range(10):
        n = int(labels.max())
        if n == 0:
            return labels
        area = np.bincount(labels.ravel(), minlength=n + 1)
        pairs = []
        for a, b in ((labels[:, :-1], labels[:, 1:]), (labels[:-1, :], labels[1:, :])):
            touch = (a != b) & (a > 0) & (b > 0)
            pairs.append(np.stack([a[touch], b[touch]], axis=1))
        pairs = np.concatenate(pairs)
        if pairs.size == 0:
            return labels
        pairs = np.concatenate([pairs, pairs[:, ::-1]])
        small = area[pairs[:, 0]] < min_area_px
        pairs = pairs[small]
        if pairs.size == 0:
            return labels
        key = pairs[:, 0].astype(np.int64) * (n + 1) + pairs[:, 1]
        uniq, counts = np.unique(key, return_counts=True)
        src, dst = np.divmod(uniq, n + 1)
        # for each small label, the neighbour with the longest shared border
        order = np.lexsort((-counts, src))
        src, dst = src[order], dst[order]
        first = np.r_[True, src[1:] != src[:-1]]
        src, dst = src[first], dst[first]
        # merge the smallest first; do not merge two small labels into each other in one pass
        target = np.arange(n + 1)
        done = np.zeros(n + 1, bool)
        lookup = dict(zip(src.tolist(), dst.tolist()))
        for s in sorted(lookup, key=lambda k: area[k]):
            d = lookup[s]
            if done[s] or done[d]:
                continue
            target[s] = d
            done[s] = done[d] = True
        if (target == np.arange(n + 1)).all():
            return labels
        labels = target[labels].astype(labels.dtype)
    return labels
