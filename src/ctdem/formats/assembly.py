"""The assembly file (``assembly.h5``, docs/file-formats.md): spheres and rigid clusters."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ctdem.errors import InputError
from ctdem.formats import hdf5

__all__ = ["Assembly", "write_assembly", "read_assembly"]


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


def assembly_datasets(asm: Assembly) -> dict:
    """The datasets of an assembly file (docs/file-formats.md)."""
    return {
        "particles/x": (asm.x, "m"), "particles/y": (asm.y, "m"), "particles/r": (asm.r, "m"),
        "particles/phase": (asm.phase.astype(np.uint8), "label"),
        "particles/cluster": (asm.cluster.astype(np.int32), "label"),
        "clusters/mass": (asm.cluster_mass, "kg"), "clusters/inertia": (asm.cluster_inertia,
                                                                        "kg m^2"),
        "clusters/x": (asm.cluster_x, "m"), "clusters/y": (asm.cluster_y, "m"),
    }


def assembly_attrs(asm: Assembly) -> dict:
    """Root and ``/clusters`` attributes of an assembly file (docs/file-formats.md)."""
    attrs = {"density_kg_m3": asm.density, "thickness_m": asm.thickness,
             "clusters/density_kg_m3": asm.density, "clusters/mass_rule": asm.mass_rule}
    for key, value in asm.attrs.items():
        attrs[key] = value
    return attrs


def write_assembly(path, asm: Assembly, inputs=(), parameters=None):
    """Write ``assembly.h5`` atomically."""
    return hdf5.write_h5(path, assembly_datasets(asm), assembly_attrs(asm), inputs=inputs,
                       parameters=parameters)


def read_assembly(path) -> Assembly:
    """Read an assembly or specimen file, checking datasets and units."""
    names = {"particles/x": "m", "particles/y": "m", "particles/r": "m",
             "particles/phase": "label", "particles/cluster": "label", "clusters/mass": "kg",
             "clusters/inertia": "kg m^2", "clusters/x": "m", "clusters/y": "m"}
    d = hdf5.read_datasets(path, list(names), units=names)
    attrs = hdf5.read_attrs(path)
    for key in ("density_kg_m3", "thickness_m"):
        if key not in attrs:
            raise InputError(path, key, "root attribute missing", "regenerate with `ctdem pack`")
    rule = hdf5.read_attrs(path, "clusters").get("mass_rule", "union")
    extra = {k: v for k, v in attrs.items()
             if k not in ("density_kg_m3", "thickness_m", "ctdem_version", "created_utc",
                          "inputs", "parameters")}
    return Assembly(d["particles/x"].astype(float), d["particles/y"].astype(float),
                    d["particles/r"].astype(float), d["particles/phase"].astype(np.uint8),
                    d["particles/cluster"].astype(np.int32), d["clusters/mass"],
                    d["clusters/inertia"], d["clusters/x"], d["clusters/y"],
                    float(attrs["density_kg_m3"]), float(attrs["thickness_m"]), rule, extra)
