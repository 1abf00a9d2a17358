"""``segment.method: trained``: a random forest on multi-scale features, trained from strokes.

Many real scans have aggregates of the paste's grey level, told apart only by their texture
and by the thin dark rims around them: no grey-level threshold separates them.  A user paints
a few strokes of each phase over the slice (any paint program, 0 where nothing is drawn,
``segment.stroke_map`` says which value is which phase); ctdem then

1. scales the grey slice by the training slice's 0.5 and 99.5 percentiles (so the model
   sees the same numbers on every slice of the same scan);
2. computes per-pixel features at scales ``sigma_min_px`` to ``sigma_max_px`` (doubling):
   the Gaussian-smoothed intensity, its gradient magnitude and the two eigenvalues of its
   Hessian (``skimage.feature.multiscale_basic_features``: intensity, edges, texture), and
   the local energy of the edge and Hessian features (their magnitude smoothed over
   ``energy_px``);
3. fits a random forest (scikit-learn ``RandomForestClassifier``, ``n_estimators`` trees of
   depth ``max_depth``, each on a bootstrap of at most ``max_samples`` stroke pixels, classes
   weighted by the inverse of their stroke share) on the stroke pixels
   (``skimage.future.fit_segmenter``);
4. predicts the class probabilities of every pixel, smooths each with a Gaussian of
   ``smoothing_px`` (a pixel's class is that of its neighbourhood: per-pixel texture features
   are noisy, the smoothed vote is not) and takes the likeliest class.

The class map then goes through ctdem's own cleaning and region rules
(:func:`ctdem.segment.classmap.segment_class_map`).  The same seed, strokes and image give the
same forest and the same phase map: the forest's ``random_state`` is ``seed`` and it is fitted
and evaluated with a fixed ``n_jobs`` (1).  The model (:class:`TrainedModel`) is saved beside
the phase map (:mod:`ctdem.formats.segmenter`) and segments other slices of the same scan.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from ctdem.errors import InputError
from ctdem.formats.labels import UNLABELLED

__all__ = ["TrainedModel", "train", "predict", "pixel_features"]

logger = logging.getLogger(__name__)

N_JOBS = 1
"""Workers of the forest and the feature filters, fixed: the results do not depend on the
machine."""


@dataclass
class TrainedModel:
    """What segments a slice: the forest and what its features were computed with.

    Attributes
    ----------
    classifier : sklearn.ensemble.RandomForestClassifier
        Fitted; its ``classes_`` are ``PHASE_*`` codes + 1 (``fit_segmenter`` keeps 0 for
        undrawn pixels).
    grey_range : (float, float)
        The training slice's 0.5 and 99.5 percentiles: every slice is scaled by these.
    sigma_min_px, sigma_max_px : float
        Feature scales in pixels.
    energy_px : float
        Gaussian sigma of the texture-energy features (0: none).
    smoothing_px : float
        Gaussian sigma of the probability smoothing.
    pixel_size_mm : float
        Of the training slice; a slice of another pixel size is refused.
    stroke_pixels : dict
        Stroke pixels per phase code the forest was trained on.
    """

    classifier: object
    grey_range: tuple
    sigma_min_px: float
    sigma_max_px: float
    energy_px: float
    smoothing_px: float
    pixel_size_mm: float
    stroke_pixels: dict


def pixel_features(image, grey_range, sigma_min_px, sigma_max_px, energy_px) -> np.ndarray:
    """The per-pixel features: ``(M, N, F)`` float32.

    Intensity, edges and the two Hessian eigenvalues at scales doubling from
    ``sigma_min_px`` to ``sigma_max_px``, then (``energy_px`` > 0) the magnitude of each
    edge and Hessian feature smoothed by a Gaussian of ``energy_px``: the local texture
    energy, which tells a grain from the paste of the same mean grey level (on the textured
    phantom it lifts the aggregate IoU from 0.83 to 0.87 at the same strokes).
    """
    from skimage.feature import multiscale_basic_features

    lo, hi = grey_range
    scaled = (np.asarray(image, np.float32) - np.float32(lo)) / np.float32(hi - lo)
    n_sigma = int(np.floor(np.log2(sigma_max_px / sigma_min_px))) + 1
    # positional: the worker count's keyword is num_workers before scikit-image 0.26
    base = multiscale_basic_features(scaled, True, True, True, sigma_min_px, sigma_max_px,
                                     n_sigma, N_JOBS).astype(np.float32)
    if energy_px <= 0:
        return base
    per_scale = base.shape[-1] // n_sigma  # intensity, edges, two eigenvalues
    energy = [ndimage.gaussian_filter(np.abs(base[..., k]), energy_px)
              for k in range(base.shape[-1]) if k % per_scale != 0]
    return np.concatenate([base, np.stack(energy, axis=-1)], axis=-1)


def train(image, strokes, pixel_size_mm, params, source="strokes") -> TrainedModel:
    """Fit the forest on the stroke pixels.

    Parameters
    ----------
    image : (M, N) ndarray
        The grey slice.
    strokes : (M, N) ndarray of uint8
        ``PHASE_*`` codes where drawn, :data:`~ctdem.formats.labels.UNLABELLED` elsewhere.
    pixel_size_mm : float
    params : dict
        The ``segment.trained`` parameters.
    source : str
        The strokes file, for error messages.

    Returns
    -------
    TrainedModel

    Raises
    ------
    InputError
        When fewer than two phases are drawn, or a phase has fewer than 10 stroke pixels.
    """
    from skimage.future import fit_segmenter
    from sklearn.ensemble import RandomForestClassifier

    if params["sigma_max_px"] < params["sigma_min_px"]:
        raise InputError("config", "segment.trained.sigma_max_px", "is below sigma_min_px",
                         "give sigma_min_px <= sigma_max_px")
    drawn = strokes != UNLABELLED
    codes, counts = np.unique(strokes[drawn], return_counts=True)
    if codes.size < 2:
        raise InputError(source, "strokes", f"{'only one phase is' if codes.size else 'nothing is'}"
                         " drawn", "draw strokes of at least two phases (void, matrix, "
                         "aggregate, outside)")
    if counts.min() < 10:
        raise InputError(source, "strokes", f"phase code {int(codes[counts.argmin()])} has "
                         f"{int(counts.min())} stroke pixels", "draw at least 10 pixels of each")
    grey = np.asarray(image, np.float64)
    lo, hi = (float(v) for v in np.percentile(grey, [0.5, 99.5]))
    if not hi > lo:
        lo, hi = float(grey.min()), float(grey.max()) if grey.max() > grey.min() else lo + 1.0
    features = pixel_features(grey, (lo, hi), params["sigma_min_px"], params["sigma_max_px"],
                              params["energy_px"])
    # fit_segmenter takes 0 as "not drawn": the forest learns codes + 1
    training = np.where(drawn, strokes.astype(np.int32) + 1, 0)
    forest = RandomForestClassifier(
        n_estimators=params["n_estimators"], max_depth=params["max_depth"],
        max_samples=min(params["max_samples"], int(drawn.sum())), class_weight="balanced",
        random_state=params["seed"], n_jobs=N_JOBS)
    fit_segmenter(training, features, forest)
    stroke_pixels = {int(c): int(n) for c, n in zip(codes, counts)}
    logger.info("trained a forest of %d trees on %d stroke pixels (%.2f %% of the slice): %s",
                params["n_estimators"], int(drawn.sum()), 100.0 * drawn.mean(), stroke_pixels)
    return TrainedModel(classifier=forest, grey_range=(lo, hi),
                        sigma_min_px=float(params["sigma_min_px"]),
                        sigma_max_px=float(params["sigma_max_px"]),
                        energy_px=float(params["energy_px"]),
                        smoothing_px=float(params["smoothing_px"]),
                        pixel_size_mm=float(pixel_size_mm), stroke_pixels=stroke_pixels)


def predict(model: TrainedModel, image, pixel_size_mm, source="image") -> np.ndarray:
    """The class (``PHASE_*`` code) of every pixel of ``image``.

    Raises
    ------
    InputError
        When the slice's pixel size differs from the training slice's by more than 1 %.
    """
    if abs(pixel_size_mm - model.pixel_size_mm) > 0.01 * model.pixel_size_mm:
        raise InputError(source, "pixel_size_mm", f"{pixel_size_mm:g} mm, the model was "
                         f"trained at {model.pixel_size_mm:g} mm", "train a model on a slice "
                         "of this pixel size (the features' scales are in pixels)")
    features = pixel_features(image, model.grey_range, model.sigma_min_px, model.sigma_max_px,
                              model.energy_px)
    rows, cols, n_features = features.shape
    proba = model.classifier.predict_proba(features.reshape(-1, n_features))
    proba = proba.reshape(rows, cols, -1).astype(np.float32)
    if model.smoothing_px > 0:
        for k in range(proba.shape[-1]):
            proba[..., k] = ndimage.gaussian_filter(proba[..., k], model.smoothing_px)
    codes = (np.asarray(model.classifier.classes_) - 1).astype(np.uint8)
    return codes[np.argmax(proba, axis=-1)]
