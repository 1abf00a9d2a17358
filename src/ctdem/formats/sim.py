"""Reading a ``sim.h5`` (docs/file-formats.md) into plain arrays for the metrics.

The time series, the particles and the root attributes are required; bonds,
broken-bond counts by kind, the energy ledger (whole, band, rest) and the
snapshots are optional, and the metrics that need them come out as NaN when
they are missing (with a log line saying so).
"""

from __future__ import annotations

import dataclasses
import logging
from pathlib import Path

import h5py
import numpy as np

from ctdem.errors import InputError
from ctdem.formats.hdf5 import require_file

__all__ = ["Sim", "Snapshot", "load_sim", "SERIES_UNITS", "ENERGY_TERMS", "SNAPSHOT_STATES"]

log = logging.getLogger(__name__)

SERIES_UNITS = {"step": None, "t": "s", "v_top": "m", "P": "N", "cmod": "m",
                "broken_bonds": None, "coordination": None}
ENERGY_TERMS = ("W", "elastic_normal", "elastic_shear", "friction", "kinetic", "damping",
                "removed_tensile", "removed_shear", "untracked", "residual")
BROKEN_KINDS = ("matrix_tension", "matrix_shear", "itz_tension", "itz_shear")
SNAPSHOT_STATES = ("pre80", "peak", "post80", "end")
_PARTICLE_UNITS = {"x0": "m", "y0": "m", "r": "m", "phase": None, "cluster": None}


@dataclasses.dataclass
class Snapshot:
    """One named state of a simulation (``/snapshots/<state>``).

    Attributes
    ----------
    name : str
        ``peak``, ``pre80``, ``post80`` or ``end``.
    attrs : dict
        ``step``, ``t``, ``P``, ``v_top``, ``cmod`` (SI).
    data : dict of str to ndarray
        ``x, y, theta, ux, uy, bond_state, contact_i, contact_j, fn, fs_x, fs_y,
        contact_bonded`` (whichever are present).
    """

    name: str
    attrs: dict
    data: dict


@dataclasses.dataclass
class Sim:
    """The content of a ``sim.h5`` that the analysis uses (SI units).

    Attributes
    ----------
    path : pathlib.Path
    attrs : dict
        Root attributes (``diameter_m``, ``thickness_m``, ``dt``, ``wall_s``, ...).
    series : dict of str to (K,) ndarray
        ``/series/{step, t, v_top, P, cmod, broken_bonds, coordination}``.
    broken : dict of str to (K,) ndarray
        ``/series/broken/*``, empty when absent.
    energy, energy_band, energy_rest : dict of str to (K,) ndarray
        ``/series/energy*/<term>``, empty when absent.
    band_width_m : float
        ``/series/energy_band`` attribute ``band_width_m`` (NaN when absent).
    bonds : dict of str to (B,) ndarray
        ``/bonds/*``, empty when absent.
    particles : dict of str to (N,) ndarray
        ``/particles/{x0, y0, r, phase, cluster}``.
    snapshots : dict of str to Snapshot
    """

    path: Path
    attrs: dict
    series: dict
    broken: dict
    energy: dict
    energy_band: dict
    energy_rest: dict
    band_width_m: float
    bonds: dict
    particles: dict
    snapshots: dict

    @property
    def diameter_m(self) -> float:
        return float(self.attrs["diameter_m"])

    @property
    def thickness_m(self) -> float:
        return float(self.attrs["thickness_m"])

    @property
    def specimen_mask(self) -> np.ndarray:
        """(N,) bool: particles of the specimen (not loading bodies, phase 3)."""
        return np.asarray(self.particles["phase"]) != 3


def _units(dset):
    found = dset.attrs.get("units")
    return found.decode() if isinstance(found, bytes) else found


def _read(h5, path, name, units=None, required=True):
    if name not in h5:
        if required:
            raise InputError(path, f"/{name}", "dataset missing",
                             "regenerate sim.h5 with `ctdem simulate` (docs/file-formats.md)")
        return None
    dset = h5[name]
    if units is not None and _units(dset) != units:
        raise InputError(path, f"/{name}", f"units are {_units(dset)!r}, expected {units!r}",
                         "store the dataset in SI with a 'units' attribute")
    return np.asarray(dset[()])


def _group(h5, path, name, keys, units=None):
    out = {}
    if name not in h5:
        return out
    for key in keys:
        value = _read(h5, path, f"{name}/{key}", units, required=False)
        if value is not None:
            out[key] = value.astype(float)
    return out


def _attrs(obj) -> dict:
    return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in obj.attrs.items()}


def load_sim(path) -> Sim:
    """Read a simulation file.

    Parameters
    ----------
    path : path-like
        A ``sim.h5`` following docs/file-formats.md.

    Returns
    -------
    Sim

    Raises
    ------
    InputError
        If the file is missing or not HDF5, a required dataset or attribute is
        missing, a unit differs, the series lengths differ, or it holds fewer
        than 3 samples.
    """
    path = require_file(path)
    try:
        h5 = h5py.File(path, "r")
    except OSError:
        raise InputError(path, None, "not an HDF5 file", "give a sim.h5 written by ctdem") from None
    with h5:
        attrs = _attrs(h5)
        for key in ("diameter_m", "thickness_m"):
            if key not in attrs:
                raise InputError(path, key, "root attribute missing",
                                 "regenerate sim.h5 with `ctdem simulate`")
            if not float(attrs[key]) > 0:
                raise InputError(path, key, f"must be > 0, got {attrs[key]!r}",
                                 "store the specimen size in metres")
        series = {k: _read(h5, path, f"series/{k}", u) for k, u in SERIES_UNITS.items()}
        lengths = {k: len(v) for k, v in series.items()}
        if len(set(lengths.values())) != 1:
            raise InputError(path, "/series", f"series lengths differ: {lengths}",
                             "write every series at the same steps")
        if lengths["P"] < 3:
            raise InputError(path, "/series/P", f"only {lengths['P']} samples",
                             "record the series more often (at least 3 samples)")
        for key in ("P", "v_top", "cmod"):
            if not np.all(np.isfinite(series[key])):
                raise InputError(path, f"/series/{key}", "holds NaN or inf",
                                 "rerun the simulation; it did not finish cleanly")
        series = {k: v.astype(np.int64) if k == "step" else v.astype(float)
                  for k, v in series.items()}
        broken = _group(h5, path, "series/broken", BROKEN_KINDS)
        energy = _group(h5, path, "series/energy", ENERGY_TERMS, "J")
        energy_band = _group(h5, path, "series/energy_band", ENERGY_TERMS, "J")
        energy_rest = _group(h5, path, "series/energy_rest", ENERGY_TERMS, "J")
        band_width_m = float(h5["series/energy_band"].attrs.get("band_width_m", np.nan)) \
            if "series/energy_band" in h5 else np.nan
        particles = {k: _read(h5, path, f"particles/{k}", u) for k, u in _PARTICLE_UNITS.items()}
        bonds = {}
        if "bonds" in h5:
            for key in ("i", "j", "kind", "break_step", "break_mode", "u0", "kn", "ks",
                        "tensile_strength", "shear_cohesion"):
                value = _read(h5, path, f"bonds/{key}", required=False)
                if value is not None:
                    bonds[key] = value
        snapshots = {}
        if "snapshots" in h5:
            for name in h5["snapshots"]:
                group = h5["snapshots"][name]
                snapshots[name] = Snapshot(name, _attrs(group),
                                           {k: np.asarray(group[k][()]) for k in group})
    missing = [k for k, v in (("series/energy", energy), ("bonds", bonds),
                              ("snapshots", snapshots)) if not v]
    if missing:
        log.warning("%s: no %s; the metrics that need them are NaN", path, ", ".join(missing))
    return Sim(path, attrs, series, broken, energy, energy_band, energy_rest, band_width_m,
               bonds, particles, snapshots)
