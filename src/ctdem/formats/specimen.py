"""The specimen file (``specimen_D{mm}.h5``, docs/file-formats.md): a disc and its bodies.

The disc's spheres and clusters (centred at (0, 0)), its loading bodies and its CMOD gauge.

:data:`SPECIMEN_DATASETS` (the assembly's datasets plus the loading bodies' and the gauge's
particle ids) and :data:`SPECIMEN_ATTRS` are the file's layout, once: :func:`write_specimen`
(stage 3, ``ctdem cut`` and ``ctdem import``) writes them and :func:`read_specimen` reads
them for the solver (:func:`ctdem.dem.scene.load_specimen` builds its scene from that).
"""

from __future__ import annotations

import numpy as np

from ctdem.errors import InputError
from ctdem.formats import hdf5
from ctdem.formats.assembly import (
    ASSEMBLY_DATASETS,
    Assembly,
    assembly_arrays,
    assembly_attrs,
    table_datasets,
)
from ctdem.formats.hdf5 import Dataset

__all__ = ["Specimen", "SPECIMEN_DATASETS", "SPECIMEN_ATTRS", "CUT_REPORT_ATTRS", "MADE_BY",
           "write_specimen", "read_specimen"]

SPECIMEN_DATASETS = ASSEMBLY_DATASETS + (
    Dataset("loading/top", "int64", "label"),  # particle ids of the top loading body
    Dataset("loading/bottom", "int64", "label"),
    Dataset("cmod/left", "int64", "label"),  # particle ids of the CMOD gauge's sides
    Dataset("cmod/right", "int64", "label"),
)
"""The datasets of a specimen file: those of ``assembly.h5`` and the ids of the bodies."""

SPECIMEN_ATTRS = ("diameter_m", "loading/kind", "loading/stiffness_factor", "cmod/kind",
                  "cmod/gauge_length_m")
"""The attributes a specimen file adds to the assembly's (``group/name`` for a group's)."""

MADE_BY = ("replicate", "angle_deg", "seed", "center_m")
"""The root attributes that say what made a specimen (``ctdem cut``'s replicates); the solver
copies them into sim.h5 and the analysis into metrics.json, so every result names its
replicate."""

CUT_REPORT_ATTRS = ("cut_fragments_dropped", "cut_fragment_spheres_dropped",
                    "cut_loose_spheres_dropped", "loading/top_contacts",
                    "loading/bottom_contacts")
"""The attributes of what ``ctdem cut`` removed and how the loaders touch, when it ran;
with rod seats also ``loading/{top,bottom}_seat_{removed,depth_m,travel_m}``."""

_CLUSTER_DATASETS = tuple(d for d in ASSEMBLY_DATASETS if d.name.startswith("clusters/"))
_BODY_DATASETS = tuple(d for d in SPECIMEN_DATASETS if d not in _CLUSTER_DATASETS)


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
        self.cut_report = None  # what ctdem cut removed and how the rods sit (specimen.run)


def write_specimen(path, spec: Specimen, inputs=(), parameters=None):
    """Write ``specimen_D{mm}.h5`` atomically (docs/file-formats.md)."""
    arrays = assembly_arrays(spec.asm)
    arrays.update({"loading/top": spec.top, "loading/bottom": spec.bottom,
                   "cmod/left": spec.cmod_left, "cmod/right": spec.cmod_right})
    datasets = table_datasets(SPECIMEN_DATASETS, arrays)
    attrs = assembly_attrs(spec.asm)
    attrs.update(zip(SPECIMEN_ATTRS, (spec.diameter, spec.loading_kind, spec.stiffness_factor,
                                      spec.cmod_kind, spec.gauge_length)))
    rep = spec.cut_report
    if rep:
        attrs.update(zip(CUT_REPORT_ATTRS, (rep["fragments_dropped"],
                                            rep["fragment_spheres_dropped"],
                                            rep["loose_spheres_dropped"], rep["contacts_top"],
                                            rep["contacts_bottom"])))
        for pole, key in (("top", "loading/top_seat"), ("bottom", "loading/bottom_seat")):
            if pole in rep["seat"]:
                q = rep["seat"][pole]
                attrs[key + "_removed"] = q["removed"]
                attrs[key + "_depth_m"] = q["depth_m"]
                attrs[key + "_travel_m"] = np.nan if q["travel_m"] is None else q["travel_m"]
    return hdf5.write_h5(path, datasets, attrs, inputs=inputs, parameters=parameters)


def read_specimen(path) -> Specimen:
    """Read a specimen file for the solver.

    Lenient where files written by hand or by other tools differ: the units of the physical
    datasets are checked, not those of the integer ids (``"label"``); the ``/clusters``
    datasets are read only when a particle is in a cluster (else the assembly's cluster
    arrays are empty); missing attributes take their defaults (``loading/stiffness_factor``
    10, ``loading/kind`` ``"rod"``, ``clusters/mass_rule`` ``"union"``; density NaN when the
    file gives none; ``cmod/gauge_length_m`` NaN).

    Raises
    ------
    InputError
        If a dataset is missing or has wrong units, or the root attribute ``diameter_m`` or
        ``thickness_m`` is missing.
    """
    units = hdf5.table_units(_BODY_DATASETS, labels=False)
    data = hdf5.read_datasets(path, [d.name for d in _BODY_DATASETS], units)
    root = hdf5.read_attrs(path)
    load_attrs = hdf5.read_attrs(path, "loading")
    for key in ("diameter_m", "thickness_m"):
        if key not in root:
            raise InputError(path, key, "root attribute missing", "regenerate with ctdem cut")
    arrays = {d.name: np.asarray(data[d.name]).astype(d.dtype) for d in _BODY_DATASETS}
    density = root.get("density_kg_m3", np.nan)
    rule = "union"
    if arrays["particles/cluster"].size and arrays["particles/cluster"].max() >= 0:
        cl_units = hdf5.table_units(_CLUSTER_DATASETS, labels=False)
        cl = hdf5.read_datasets(path, [d.name for d in _CLUSTER_DATASETS], cl_units)
        arrays.update({d.name: cl[d.name] for d in _CLUSTER_DATASETS})
        cl_attrs = hdf5.read_attrs(path, "clusters")
        density = cl_attrs.get("density_kg_m3", density)
        rule = cl_attrs.get("mass_rule", rule)
    else:
        arrays.update({d.name: np.zeros(0) for d in _CLUSTER_DATASETS})
    cmod_attrs = hdf5.read_attrs(path, "cmod")
    extra = {k: v for k, v in root.items()
             if k not in ("density_kg_m3", "thickness_m", "diameter_m", "ctdem_version",
                          "created_utc", "inputs", "parameters")}
    asm = Assembly(arrays["particles/x"], arrays["particles/y"], arrays["particles/r"],
                   arrays["particles/phase"], arrays["particles/cluster"],
                   arrays["clusters/mass"], arrays["clusters/inertia"], arrays["clusters/x"],
                   arrays["clusters/y"], float(density), float(root["thickness_m"]), rule,
                   extra)
    return Specimen(asm, root["diameter_m"], arrays["loading/top"], arrays["loading/bottom"],
                    load_attrs.get("kind", "rod"), load_attrs.get("stiffness_factor", 10.0),
                    arrays["cmod/left"], arrays["cmod/right"], cmod_attrs.get("kind"),
                    cmod_attrs.get("gauge_length_m", np.nan))
