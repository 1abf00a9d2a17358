"""The specimen file (``specimen_D{mm}.h5``, docs/file-formats.md): a disc, its loading bodies and its CMOD gauge."""

from __future__ import annotations

import numpy as np

from ctdem.formats import hdf5
from ctdem.formats.assembly import Assembly, assembly_attrs, assembly_datasets

__all__ = ["Specimen", "write_specimen"]


class Specimen:
    """A disc specimen: an :class:`Assembly` centred at (0, 0) plus loading and gauge ids."""

    def __init__(self, asm: Assembly, diameter, top, bottom, loading_kind, stiffness_factor,
                 cmod_left, cmod_right, cmod_kind, gauge_length):
        self.asm = asm
        self.diameter = float(diameter)
        self.top = np.asarray(top, np.int64)
        self.bottom = np.asarray(bottom, np.int64)
        self.loading_kind = loading_kind
        self.stiffness_factor = float(stiffness_factor)
        self.cmod_left = np.asarray(cmod_left, np.int64)
        self.cmod_right = np.asarray(cmod_right, np.int64)
        self.cmod_kind = cmod_kind
        self.gauge_length = float(gauge_length)
        self.cut_report = None  # what ctdem cut removed and how the rods sit (run_cut)


def write_specimen(path, spec: Specimen, inputs=(), parameters=None):
    """Write ``specimen_D{mm}.h5`` atomically (docs/file-formats.md)."""
    datasets = assembly_datasets(spec.asm)
    datasets.update({"loading/top": (spec.top, "label"), "loading/bottom": (spec.bottom, "label"),
                     "cmod/left": (spec.cmod_left, "label"),
                     "cmod/right": (spec.cmod_right, "label")})
    attrs = assembly_attrs(spec.asm)
    attrs.update({"diameter_m": spec.diameter, "loading/kind": spec.loading_kind,
                  "loading/stiffness_factor": spec.stiffness_factor,
                  "cmod/kind": spec.cmod_kind, "cmod/gauge_length_m": spec.gauge_length})
    rep = spec.cut_report
    if rep:
        attrs.update({"cut_fragments_dropped": rep["fragments_dropped"],
                      "cut_fragment_spheres_dropped": rep["fragment_spheres_dropped"],
                      "cut_loose_spheres_dropped": rep["loose_spheres_dropped"],
                      "loading/top_contacts": rep["contacts_top"],
                      "loading/bottom_contacts": rep["contacts_bottom"]})
        for pole, key in (("top", "loading/top_seat"), ("bottom", "loading/bottom_seat")):
            if pole in rep["seat"]:
                q = rep["seat"][pole]
                attrs[key + "_removed"] = q["removed"]
                attrs[key + "_depth_m"] = q["depth_m"]
                attrs[key + "_travel_m"] = np.nan if q["travel_m"] is None else q["travel_m"]
    return hdf5.write_h5(path, datasets, attrs, inputs=inputs, parameters=parameters)
