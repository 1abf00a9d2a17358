"""The assembly file (``assembly.h5``, docs/file-formats.md): spheres and rigid clusters.

:class:`Assembly` is the in-memory form that stages 2 and 3 pass on;
:data:`ASSEMBLY_DATASETS` is the file's table of datasets, which drives both
:func:`write_assembly` and :func:`read_assembly` (and the first part of a specimen file,
:mod:`ctdem.formats.specimen`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ctdem.errors import InputError
from ctdem.formats import hdf5
from ctdem.formats.hdf5 import Dataset

__all__ = ["Assembly", "ASSEMBLY_DATASETS", "ASSEMBLY_ROOT_ATTRS", "ASSEMBLY_ATTRS",
           "assembly_arrays", "assembly_datasets", "assembly_attrs", "table_datasets",
           "write_assembly", "read_assembly", "sphere_count"]


@dataclass
class Assembly:
    """Spheres of an assembly or specimen (SI units), with their rigid clusters."""

    x: np.ndarray
    y: np.ndarray
    r: np.ndarray
    phase: np.ndarray
    cluster: np.ndarray
    cluster_mass: np.ndarray
    cluster_inertia: np.ndarray
    cluster_x: np.ndarray
    cluster_y: np.ndarray
    density: float
    thickness: float
    mass_rule: str
    attrs: dict = field(default_factory=dict)

    @property
    def n(self) -> int:
        """Number of spheres."""
        return int(self.x.size)


ASSEMBLY_DATASETS = (
    Dataset("particles/x", "float64", "m"),
    Dataset("particles/y", "float64", "m"),
    Dataset("particles/r", "float64", "m"),
    Dataset("particles/phase", "uint8", "label"),  # PHASE_* codes of codes.py
    Dataset("particles/cluster", "int32", "label"),  # -1 free, else a cluster index
    Dataset("clusters/mass", "float64", "kg"),
    Dataset("clusters/inertia", "float64", "kg m^2"),  # about z through the centroid
    Dataset("clusters/x", "float64", "m"),
    Dataset("clusters/y", "float64", "m"),
)
"""The datasets of ``assembly.h5`` (and the first ones of a specimen file)."""

ASSEMBLY_ROOT_ATTRS = ("density_kg_m3", "thickness_m")
"""The root attributes every assembly file carries; the informative ones of
``Assembly.attrs`` (``mesostructure``, ``field_m``, ...) come beside them."""

ASSEMBLY_ATTRS = ASSEMBLY_ROOT_ATTRS + ("clusters/density_kg_m3", "clusters/mass_rule")
"""Every attribute an assembly file carries (``group/name`` for a group's)."""

_PROVENANCE = ("ctdem_version", "created_utc", "inputs", "parameters")


def assembly_arrays(asm: Assembly) -> dict:
    """The arrays of an assembly by the dataset names of :data:`ASSEMBLY_DATASETS`."""
    return {"particles/x": asm.x, "particles/y": asm.y, "particles/r": asm.r,
            "particles/phase": asm.phase, "particles/cluster": asm.cluster,
            "clusters/mass": asm.cluster_mass, "clusters/inertia": asm.cluster_inertia,
            "clusters/x": asm.cluster_x, "clusters/y": asm.cluster_y}


def table_datasets(table, arrays: dict) -> dict:
    """``{name: (array in the table's dtype, unit)}`` for :func:`ctdem.formats.hdf5.write_h5`."""
    return {d.name: (np.asarray(arrays[d.name], d.dtype), d.unit) for d in table}


def assembly_datasets(asm: Assembly) -> dict:
    """The datasets of an assembly file (docs/file-formats.md), from :data:`ASSEMBLY_DATASETS`."""
    return table_datasets(ASSEMBLY_DATASETS, assembly_arrays(asm))


def assembly_attrs(asm: Assembly) -> dict:
    """Root and ``/clusters`` attributes of an assembly file (docs/file-formats.md)."""
    attrs = dict(zip(ASSEMBLY_ATTRS, (asm.density, asm.thickness, asm.density, asm.mass_rule)))
    for key, value in asm.attrs.items():
        attrs[key] = value
    return attrs


def write_assembly(path, asm: Assembly, inputs=(), parameters=None):
    """Write ``assembly.h5`` atomically."""
    return hdf5.write_h5(path, assembly_datasets(asm), assembly_attrs(asm), inputs=inputs,
                       parameters=parameters)


def sphere_count(path) -> int:
    """Spheres in an assembly or specimen file, from the shape of ``/particles/x`` alone."""
    return int(np.prod(hdf5.dataset_shape(path, "particles/x")))


def read_assembly(path) -> Assembly:
    """Read an assembly or specimen file, checking datasets and units."""
    units = hdf5.table_units(ASSEMBLY_DATASETS)
    d = hdf5.read_datasets(path, list(units), units=units)
    attrs = hdf5.read_attrs(path)
    for key in ASSEMBLY_ROOT_ATTRS:
        if key not in attrs:
            raise InputError(path, key, "root attribute missing", "regenerate with `ctdem pack`")
    rule = hdf5.read_attrs(path, "clusters").get("mass_rule", "union")
    extra = {k: v for k, v in attrs.items()
             if k not in ASSEMBLY_ROOT_ATTRS + _PROVENANCE}
    a = {t.name: d[t.name].astype(t.dtype) for t in ASSEMBLY_DATASETS}
    return Assembly(a["particles/x"], a["particles/y"], a["particles/r"], a["particles/phase"],
                    a["particles/cluster"], a["clusters/mass"], a["clusters/inertia"],
                    a["clusters/x"], a["clusters/y"], float(attrs["density_kg_m3"]),
                    float(attrs["thickness_m"]), rule, extra)
