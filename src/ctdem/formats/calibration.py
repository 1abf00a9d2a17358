"""The calibration file (``calibration.yaml``, ``ctdem calibrate``; docs/file-formats.md).

A YAML file of two sections, so that it can be given as it is to a study
(``snakemake --configfile calibration.yaml``, ``ctdem simulate --config calibration.yaml``):

- ``material``: the whole ``material`` section of the configuration at the micro-parameters
  found (the ITZ at its ratios to the matrix), in the schema's units;
- ``calibration``: the record, read by no stage (the schema takes it as it is), with the
  keys of :data:`RECORD_FIELDS` (SI units, the unit in each name).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml

from ctdem.errors import InputError
from ctdem.formats.hdf5 import atomic_path

__all__ = ["RECORD_FIELDS", "write_calibration", "read_calibration"]

#: the record's keys and what each holds
RECORD_FIELDS = {
    "ctdem_version": "the version that wrote it",
    "created_utc": "when",
    "inputs": "sha256 of each input file, by path",
    "source": "what the specimen was made from (assembly path, random, lattice)",
    "specimen": "width_m, height_m, thickness_m (L), particles of the test rectangle",
    "targets": "the targets, SI (E_Pa, nu, f_t_Pa, f_c_Pa, f_st_Pa)",
    "tolerance": "largest relative misfit accepted",
    "parameters": "the material keys the calibration moved",
    "micro_parameters": "their values found, with the ITZ values that follow them",
    "start": "the material values the search started from",
    "measured": "E_Pa, nu, f_t_Pa, f_c_Pa (and f_st_Pa) measured at the values found",
    "misfit": "measured / target - 1 of every target",
    "how": "how each value was measured: test, strain_window or peak_strain, peak_reached",
    "tests": "each virtual test at the values found: dt_s, platen_velocity_m_s, "
             "transits_to_scale, strain_scale, grip_bonds, window, stop_reason; the "
             "splitting test's f_st_Pa, P_max_N, diameter_m, thickness_m, particles, "
             "complete, failure_mode, quasi_static, steps, wall_s",
    "history": "every parameter set tried: parameters, measured, misfit, peaks_reached",
}


def _plain(value):
    """YAML-safe copy: numpy scalars to Python, tuples to lists, NaN and inf to None."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def write_calibration(path, material: dict, record: dict) -> Path:
    """Write ``calibration.yaml`` atomically.

    Parameters
    ----------
    path : path-like
    material : dict
        The ``material`` section at the values found.
    record : dict
        The keys of :data:`RECORD_FIELDS`, each present.

    Returns
    -------
    Path
    """
    missing = sorted(set(RECORD_FIELDS) - set(record))
    if missing:
        raise ValueError(f"calibration record lacks {missing}")
    extra = sorted(set(record) - set(RECORD_FIELDS))
    if extra:
        raise ValueError(f"calibration record has unknown keys {extra}")
    text = yaml.safe_dump(_plain({"material": material,
                                  "calibration": {k: record[k] for k in RECORD_FIELDS}}),
                          sort_keys=False, default_flow_style=None, width=100)
    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_text("# ctdem calibrate: give this file to a study as --configfile / "
                       "--config\n" + text)
    return path


def read_calibration(path) -> tuple[dict, dict]:
    """Read ``calibration.yaml``: ``(material, record)``.

    Raises
    ------
    InputError
        When the file is missing, not YAML, or lacks ``material`` or one of the record's keys.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(path, None, "calibration file not found", "run `ctdem calibrate`")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        raise InputError(path, None, f"not valid YAML ({exc.__class__.__name__})",
                         "rewrite it with `ctdem calibrate`") from None
    if not isinstance(data, dict) or not isinstance(data.get("material"), dict) \
            or not isinstance(data.get("calibration"), dict):
        raise InputError(path, "material/calibration", "missing",
                         "rewrite it with `ctdem calibrate`")
    missing = sorted(set(RECORD_FIELDS) - set(data["calibration"]))
    if missing:
        raise InputError(path, f"calibration.{missing[0]}", "missing",
                         "rewrite it with `ctdem calibrate`")
    return data["material"], data["calibration"]
