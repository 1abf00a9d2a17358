"""The trained segmenter file (``segment/model.joblib``, docs/file-formats.md).

A joblib (pickle) file of one dict:

- ``format`` ``"ctdem-segmenter"``, ``format_version`` 1, ``ctdem_version``,
  ``sklearn_version`` (a forest pickled by one scikit-learn may not load in another);
- ``fields``: the fields of :class:`ctdem.segment.trained.TrainedModel` (the fitted
  ``RandomForestClassifier``, the training slice's grey range, the feature scales, the
  smoothing, the pixel size in mm and the stroke pixels per phase code).

Like every pickle, a model file runs code when loaded: load only files you made or trust.
Writes are atomic (:func:`ctdem.formats.hdf5.atomic_path`).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

from ctdem import __version__
from ctdem.errors import InputError
from ctdem.formats.hdf5 import atomic_path

__all__ = ["write_segmenter", "read_segmenter", "FORMAT", "FORMAT_VERSION"]

FORMAT = "ctdem-segmenter"
FORMAT_VERSION = 1


def write_segmenter(path, model) -> None:
    """Write a :class:`~ctdem.segment.trained.TrainedModel` atomically."""
    import joblib
    import sklearn

    payload = {"format": FORMAT, "format_version": FORMAT_VERSION,
               "ctdem_version": __version__, "sklearn_version": sklearn.__version__,
               "fields": {f.name: getattr(model, f.name) for f in dataclasses.fields(model)}}
    with atomic_path(path) as tmp:
        joblib.dump(payload, tmp)


def read_segmenter(path):
    """Read a model written by :func:`write_segmenter`.

    Returns
    -------
    ctdem.segment.trained.TrainedModel

    Raises
    ------
    InputError
        If the file is missing, not a ctdem segmenter, or of another format version.
    """
    import joblib

    from ctdem.segment.trained import TrainedModel

    if not Path(path).is_file():
        raise InputError(path, "segment.model", "model file not found", "check the path")
    try:
        payload = joblib.load(path)
    except Exception as exc:  # pickle raises many kinds on a foreign file
        raise InputError(path, "segment.model", f"not a readable model ({exc.__class__.__name__})",
                         "give a segment/model.joblib written by a trained segmentation") from None
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise InputError(path, "segment.model", "not a ctdem segmenter",
                         "give a segment/model.joblib written by a trained segmentation")
    if payload.get("format_version") != FORMAT_VERSION:
        raise InputError(path, "format_version", f"{payload.get('format_version')}, this ctdem "
                         f"reads {FORMAT_VERSION}", "train the model again")
    return TrainedModel(**payload["fields"])
