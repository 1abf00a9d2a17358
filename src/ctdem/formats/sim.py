"""``sim.h5`` (docs/file-formats.md): written once by ``ctdem simulate``, read by the metrics.

One table of datasets (:data:`SERIES`, :data:`BROKEN`, :data:`ENERGY_TERMS`, :data:`BONDS`,
:data:`PARTICLES`, :data:`SNAPSHOT_FIELDS`: name, dtype, unit) drives both the writer
(:func:`write_sim`) and the reader (:func:`load_sim`); :func:`layout` lists every dataset
path.  The time series, the particles and the root attributes are required; bonds,
broken-bond counts by kind, the energy ledger (whole, band, rest) and the snapshots are
optional, and the metrics that need them come out as NaN when they are missing (with a log
line saying so).  The reader checks the unit of every dataset with a physical unit in the
series, the energy ledger and the particles (``"1"`` and ``"label"`` are not checked: files
made by hand label integer columns either way).
"""

from __future__ import annotations

import dataclasses
import logging
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ctdem.errors import InputError
from ctdem.formats.hdf5 import open_h5, require_file, write_h5

__all__ = ["Sim", "Snapshot", "Field", "load_sim", "write_sim", "layout", "SERIES", "BROKEN",
           "ENERGY_GROUPS", "ENERGY_TERMS", "BONDS", "PARTICLES", "SNAPSHOT_FIELDS",
           "SNAPSHOT_STATES"]

log = logging.getLogger(__name__)


class Field(NamedTuple):
    """One dataset of sim.h5: its name in its group, its dtype, its ``units`` attribute."""

    name: str
    dtype: type
    units: str
    required: bool = True


#: ``/series/<name>``, one value per output row (dt and P_bottom may be absent)
SERIES = (Field("step", np.int64, "1"), Field("t", np.float64, "s"),
          Field("dt", np.float64, "s", False), Field("v_top", np.float64, "m"),
          Field("P", np.float64, "N"), Field("P_bottom", np.float64, "N", False),
          Field("cmod", np.float64, "m"), Field("broken_bonds", np.int64, "1"),
          Field("coordination", np.float64, "1"))
#: ``/series/broken/<name>``: cumulative broken bonds by bond kind and break mode
BROKEN = tuple(Field(k, np.int64, "1") for k in ("matrix_tension", "matrix_shear",
                                                  "itz_tension", "itz_shear"))
#: ``/series/<group>/<term>`` (float64, J): the energy ledger of the whole specimen and of
#: the band and the rest
ENERGY_GROUPS = ("energy", "energy_band", "energy_rest")
ENERGY_TERMS = ("W", "elastic_normal", "elastic_shear", "friction", "kinetic", "damping",
                "removed_tensile", "removed_shear", "untracked", "residual")
#: ``/bonds/<name>``, one value per bond
BONDS = (Field("i", np.int64, "1"), Field("j", np.int64, "1"), Field("kind", np.uint8, "label"),
         Field("u0", np.float64, "m"), Field("kn", np.float64, "N/m"),
         Field("ks", np.float64, "N/m"), Field("tensile_strength", np.float64, "N"),
         Field("shear_cohesion", np.float64, "N"), Field("break_step", np.int64, "1"),
         Field("break_mode", np.uint8, "label"))
#: ``/particles/<name>``: the initial configuration
PARTICLES = (Field("x0", np.float64, "m"), Field("y0", np.float64, "m"),
             Field("r", np.float64, "m"), Field("phase", np.uint8, "label"),
             Field("cluster", np.int32, "label"))
#: ``/snapshots/<state>/<name>``
SNAPSHOT_STATES = ("pre80", "peak", "post80", "end")
SNAPSHOT_FIELDS = (Field("x", np.float64, "m"), Field("y", np.float64, "m"),
                   Field("theta", np.float64, "rad"), Field("ux", np.float64, "m"),
                   Field("uy", np.float64, "m"), Field("bond_state", np.uint8, "label"),
                   Field("contact_i", np.int64, "1"), Field("contact_j", np.int64, "1"),
                   Field("fn", np.float64, "N"), Field("fs_x", np.float64, "N"),
                   Field("fs_y", np.float64, "N"), Field("contact_bonded", np.bool_, "1"))
_ENERGY = tuple(Field(t, np.float64, "J") for t in ENERGY_TERMS)
_SIM_GROUPS = (("series", SERIES), ("series/broken", BROKEN),
               *((f"series/{g}", _ENERGY) for g in ENERGY_GROUPS),
               ("bonds", BONDS), ("particles", PARTICLES),
               ("snapshots/<state>", SNAPSHOT_FIELDS))


def layout() -> dict:
    """Every dataset of sim.h5: ``{path: Field}`` (``<state>`` for a snapshot's name)."""
    return {f"{group}/{f.name}": f for group, fields in _SIM_GROUPS for f in fields}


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


def _checked(units):
    return None if units in ("1", "label") else units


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


def _group(h5, path, name, fields, check_units=True):
    out = {}
    if name not in h5:
        return out
    for f in fields:
        value = _read(h5, path, f"{name}/{f.name}", _checked(f.units) if check_units else None,
                      required=False)
        if value is not None:
            out[f.name] = value.astype(float)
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
    with open_h5(path, "a sim.h5 written by ctdem") as h5:
        attrs = _attrs(h5)
        for key in ("diameter_m", "thickness_m"):
            if key not in attrs:
                raise InputError(path, key, "root attribute missing",
                                 "regenerate sim.h5 with `ctdem simulate`")
            if not float(attrs[key]) > 0:
                raise InputError(path, key, f"must be > 0, got {attrs[key]!r}",
                                 "store the specimen size in metres")
        series = {f.name: _read(h5, path, f"series/{f.name}", _checked(f.units), f.required)
                  for f in SERIES}
        series = {k: v for k, v in series.items() if v is not None}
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
        broken = _group(h5, path, "series/broken", BROKEN, check_units=False)
        energy, energy_band, energy_rest = (_group(h5, path, f"series/{g}", _ENERGY)
                                            for g in ENERGY_GROUPS)
        band_width_m = float(h5["series/energy_band"].attrs.get("band_width_m", np.nan)) \
            if "series/energy_band" in h5 else np.nan
        particles = {f.name: _read(h5, path, f"particles/{f.name}", _checked(f.units))
                     for f in PARTICLES}
        bonds = {}
        if "bonds" in h5:
            for f in BONDS:
                value = _read(h5, path, f"bonds/{f.name}", required=False)
                if value is not None:
                    bonds[f.name] = value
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


def write_sim(path, sim: Sim, *, inputs=(), parameters=None) -> Path:
    """Write a simulation to ``path`` (sim.h5), once and atomically.

    Every dataset of the fixed layout (:func:`layout`) that ``sim`` holds is written with
    its dtype and ``units`` from the table; ``sim.path`` is not used.

    Parameters
    ----------
    path : path-like
    sim : Sim
        ``series``, ``broken``, ``energy*`` (each term, when present), ``bonds``,
        ``particles``, ``snapshots`` and the root ``attrs``; ``band_width_m`` becomes the
        attribute of ``/series/energy_band`` unless it is NaN.
    inputs : sequence of path-like
        Input files of the provenance.
    parameters : mapping, optional
        The configuration of the provenance.

    Returns
    -------
    pathlib.Path
    """
    groups = {"series": sim.series, "series/broken": sim.broken, "series/energy": sim.energy,
              "series/energy_band": sim.energy_band, "series/energy_rest": sim.energy_rest,
              "bonds": sim.bonds, "particles": sim.particles}
    datasets = {}
    for group, fields in _SIM_GROUPS:
        if group == "snapshots/<state>":
            sources = {f"snapshots/{name}": snap.data for name, snap in sim.snapshots.items()}
        else:
            sources = {group: groups[group]}
        for where, data in sources.items():
            for f in fields:
                if f.name in data:
                    array = np.asarray(data[f.name]).astype(f.dtype, copy=False)
                    datasets[f"{where}/{f.name}"] = (array, f.units)
    attrs = dict(sim.attrs)
    for name, snap in sim.snapshots.items():
        attrs.update({f"snapshots/{name}/{k}": v for k, v in snap.attrs.items()})
    if not np.isnan(sim.band_width_m):
        attrs["series/energy_band/band_width_m"] = sim.band_width_m
    return write_h5(path, datasets, attrs, inputs=inputs, parameters=parameters)
