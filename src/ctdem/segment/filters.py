"""Denoising and brightness-bias correction of a CT slice, before classification.

Denoising: a median filter by default
--------------------------------------
CT noise in concrete slices is close to Gaussian with a few impulse outliers (hot pixels,
streak ends), and the phases have sharp, angular boundaries whose position sets the
aggregate area.  A small median filter (3 x 3 or 5 x 5) removes isolated outliers and
halves the Gaussian noise without moving a straight or convex boundary (a median is
edge-preserving: at a step it returns one side or the other, never a blend), it keeps
corners better than a Gaussian of the same noise reduction, it has no tuning parameter
beyond its size, and OpenCV runs it in O(1) per pixel on 8 and 16-bit data (a 2000 x 2000
slice in tens of milliseconds).  Non-local means or total variation denoise more but cost
seconds to minutes per slice and need a noise-level parameter; they are not needed when the
phase contrast is several noise standard deviations, as it is in concrete CT.  ``gaussian``
and ``bilateral`` are offered for comparison.

Bias correction
---------------
Beam hardening and detector drift leave a smooth trend over the slice.  The trend is fitted
to the pixels of one phase only (the matrix, the largest and most uniform one), so that the
grains do not pull it, and subtracted (additive model: the trend is an offset of the
reconstructed attenuation, the same for every phase).  ``radial`` fits a polynomial of the
distance to a centre (the centre is the stationary point of a fitted 2-D quadratic, or
given), held constant beyond the farthest fitted pixels so that it never extrapolates into
air or corners; ``planar`` fits ``a + b x + c y``.  A robust second pass drops pixels more than
3 scaled MADs from the first fit.
"""

from __future__ import annotations

import logging

import cv2
import numpy as np
from scipy import ndimage

__all__ = ["denoise", "fit_bias", "to_uint16"]

logger = logging.getLogger(__name__)

_FIT_SAMPLES = 200_000  # pixels used for a trend fit (a random subset of the mask)


def to_uint16(image: np.ndarray) -> tuple[np.ndarray, float, float]:
    """Map an image linearly onto 0..65535.

    Returns
    -------
    scaled : (M, N) ndarray of uint16
    lo, scale : float
        ``image ~= lo + scaled * scale``.
    """
    lo = float(image.min())
    hi = float(image.max())
    scale = (hi - lo) / 65535.0 if hi > lo else 1.0
    scaled = np.rint((image - lo) / scale).astype(np.uint16)
    return scaled, lo, scale


def denoise(image: np.ndarray, method: str = "median", size_px: int = 3) -> np.ndarray:
    """Denoise a grey image.

    Parameters
    ----------
    image : (M, N) ndarray
        Grey values in any scale.
    method : {"median", "gaussian", "bilateral", "none"}
        See the module notes for the choice.
    size_px : int
        Filter width in pixels (odd; the Gaussian uses ``sigma = size_px / 4``).

    Returns
    -------
    (M, N) ndarray of float32
        In the input's scale.
    """
    image = np.asarray(image, dtype=np.float32)
    size_px = int(size_px) | 1
    if method == "none" or size_px <= 1:
        return image.copy()
    if method == "median":
        scaled, lo, scale = to_uint16(image)
        if size_px <= 5:
            out = cv2.medianBlur(scaled, size_px)
        else:
            out = ndimage.median_filter(scaled, size=size_px)
        return (lo + out.astype(np.float32) * scale).astype(np.float32)
    if method == "gaussian":
        return cv2.GaussianBlur(image, (0, 0), sigmaX=size_px / 4.0)
    if method == "bilateral":
        spread = float(np.percentile(image, 99) - np.percentile(image, 1)) or 1.0
        return cv2.bilateralFilter(image, size_px, sigmaColor=0.1 * spread,
                                   sigmaSpace=size_px / 2.0)
    raise ValueError(f"unknown denoise method {method!r}")


def fit_bias(image: np.ndarray, mask: np.ndarray, mode: str = "radial", degree: int = 4,
             centre_px: tuple[float, float] | None = None, seed: int = 0) -> np.ndarray:
    """Fit a smooth trend to the pixels of ``mask``.

    Parameters
    ----------
    image : (M, N) ndarray
        The (denoised) grey image.
    mask : (M, N) ndarray of bool
        Pixels of one phase (the matrix), on which the trend is fitted.
    mode : {"radial", "planar", "none"}
        Trend model.
    degree : int
        Degree of the radial polynomial.
    centre_px : (row, col), optional
        Centre of the radial trend; fitted when ``None``.
    seed : int
        Seed of the subsample of fitted pixels.

    Returns
    -------
    (M, N) ndarray of float32
        The trend minus its mean over ``mask`` (add nothing on average).
    """
    rows, cols = image.shape
    if mode == "none" or mask.sum() < 50:
        return np.zeros(image.shape, np.float32)
    idx = np.flatnonzero(mask)
    if idx.size > _FIT_SAMPLES:
        idx = np.random.default_rng(seed).choice(idx, _FIT_SAMPLES, replace=False)
    r, c = np.divmod(idx, cols)
    values = image.ravel()[idx].astype(np.float64)
    half = 0.5 * max(rows, cols)
    y = (r - rows / 2.0) / half  # normalised coordinates, about the image centre
    x = (c - cols / 2.0) / half
    if mode == "planar":
        def design(yy, xx):
            return np.stack([np.ones_like(xx), xx, yy], axis=-1)
        centre = None
    elif mode == "radial":
        if centre_px is None:
            centre = _quadratic_centre(x, y, values)
        else:
            centre = ((centre_px[1] - cols / 2.0) / half, (centre_px[0] - rows / 2.0) / half)
        cx, cy = centre

        r_fit = np.hypot(x - cx, y - cy)
        r_max = float(np.percentile(r_fit, 99.5))  # no extrapolation beyond the fitted pixels

        def design(yy, xx):
            rr = np.minimum(np.hypot(xx - cx, yy - cy), r_max)
            return np.stack([rr ** k for k in range(degree + 1)], axis=-1)
    else:
        raise ValueError(f"unknown bias mode {mode!r}")
    coef = _robust_lstsq(design(y, x), values)
    yy = ((np.arange(rows, dtype=np.float32) - rows / 2.0) / half)[:, None]
    xx = ((np.arange(cols, dtype=np.float32) - cols / 2.0) / half)[None, :]
    if mode == "planar":
        trend = (coef[0] + coef[1] * xx + coef[2] * yy).astype(np.float32)
    else:  # Horner in r, one (M, N) array at a time
        rr = np.minimum(np.sqrt((xx - np.float32(cx)) ** 2 + (yy - np.float32(cy)) ** 2),
                        np.float32(r_max))
        trend = np.full((rows, cols), coef[-1], np.float32)
        for c in coef[-2::-1]:
            trend *= rr
            trend += np.float32(c)
    trend -= np.float32(trend[mask].mean())
    if centre is not None:
        logger.info("radial bias centred at row %.0f, col %.0f, amplitude %.3g",
                    centre[1] * half + rows / 2.0, centre[0] * half + cols / 2.0,
                    float(trend[mask].max() - trend[mask].min()))
    return trend


def _quadratic_centre(x, y, values):
    """Stationary point of the least-squares quadratic surface; (0, 0) when degenerate."""
    a = np.stack([np.ones_like(x), x, y, x * x, x * y, y * y], axis=-1)
    coef = _robust_lstsq(a, values)
    _, b, c, d, e, f = coef
    hessian = np.array([[2 * d, e], [e, 2 * f]])
    if abs(np.linalg.det(hessian)) < 1e-12 * max(1.0, np.abs(hessian).max() ** 2):
        return 0.0, 0.0
    cx, cy = np.linalg.solve(hessian, [-b, -c])
    if not (np.isfinite(cx) and np.isfinite(cy)) or np.hypot(cx, cy) > 2.0:
        return 0.0, 0.0  # far outside the image: the trend is nearly planar, use the centre
    return float(cx), float(cy)


def _robust_lstsq(a, values):
    coef = np.linalg.lstsq(a, values, rcond=None)[0]
    residual = values - a @ coef
    mad = 1.4826 * np.median(np.abs(residual - np.median(residual)))
    if mad > 0:
        keep = np.abs(residual) < 3 * mad
        if keep.sum() > a.shape[1] * 10:
            coef = np.linalg.lstsq(a[keep], values[keep], rcond=None)[0]
    return coef
