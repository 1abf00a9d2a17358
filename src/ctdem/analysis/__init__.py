"""Stage 5, analyze: ``sim.h5 -> metrics.json`` (and a one-row CSV beside it).

:func:`analyze` computes every metric of one Brazilian test from a simulation file:
strength (:mod:`.strength`), fracture process zone and crack displacements
(:mod:`.fpz`), energy (:mod:`.energy`), bonds and contacts (:mod:`.contacts`).
Key names follow DESIGN.md (``D_mm, particles, sigma_max_MPa, v_over_D_peak,
cmod_peak_mm, alpha_deg, fpz_width_mm, snap_back, coordination_{start,peak,end},
broken_bonds_{peak,end}, energy_shares_peak{...}, wall_s``) with more beside them;
``v_over_D_*`` are plain ratios (not percent).
"""

from __future__ import annotations

import csv
import json
import logging
import math
import os
from pathlib import Path

import numpy as np

from ctdem import __version__
from ctdem.analysis import contacts, energy, fpz, strength
from ctdem.analysis.simfile import SNAPSHOT_STATES, Sim, load_sim
from ctdem.errors import InputError
from ctdem.io import atomic_path, file_sha256

__all__ = ["analyze", "analyze_file", "write_metrics", "flatten", "load_metrics", "load_sim",
           "Sim"]

log = logging.getLogger(__name__)


def _thickness(sim: Sim, options: dict) -> float:
    value = options.get("thickness_mm")
    return sim.thickness_m if value is None else float(value) / 1000.0


def _downsample(n: int, points: int, keep: int) -> np.ndarray:
    if n <= points:
        return np.arange(n)
    idx = np.unique(np.concatenate([np.linspace(0, n - 1, points).round().astype(int), [keep]]))
    return idx


def _state_index(sim: Sim, name: str, ipk: int):
    """Series index and snapshot of a named state (snapshot None when not stored)."""
    snap = sim.snapshots.get(name)
    step = sim.series["step"]
    if snap is not None and "step" in snap.attrs:
        return int(np.argmin(np.abs(step - int(snap.attrs["step"])))), snap
    return (ipk if name == "peak" else len(step) - 1 if name == "end" else None), snap


def _mid_bond_xy(sim: Sim):
    x0, y0 = sim.particles["x0"], sim.particles["y0"]
    i, j = sim.bonds["i"], sim.bonds["j"]
    return 0.5 * (x0[i] + x0[j]), 0.5 * (y0[i] + y0[j])


def analyze(sim: Sim, options: dict | None = None) -> dict:
    """Every metric of one simulation.

    Parameters
    ----------
    sim : Sim
        As read by :func:`load_sim`.
    options : dict, optional
        The ``analysis`` section of the configuration (defaults filled by
        :func:`ctdem.config.load_config`).

    Returns
    -------
    dict
        JSON-ready metrics (NaN where an input was missing); see the module docstring.
    """
    from ctdem.config import defaults

    opts = {**defaults()["analysis"], **(options or {})}
    if not opts["alpha_lower"] < opts["alpha_upper"]:
        raise InputError("config", "analysis.alpha_lower",
                         f"{opts['alpha_lower']} is not below alpha_upper {opts['alpha_upper']}",
                         "give 0 < alpha_lower < alpha_upper <= 1")
    D = sim.diameter_m
    L = _thickness(sim, opts)
    s = sim.series
    P, v, cmod = s["P"], s["v_top"], s["cmod"]
    sigma = strength.nominal_stress(P, D, L)
    ipk = strength.peak_index(P)
    step_peak = int(s["step"][ipk])
    alpha = strength.softening_angle(sigma, cmod, D, upper=opts["alpha_upper"],
                                     lower=opts["alpha_lower"], unit=opts["alpha_cmod_unit"])
    snap = strength.snap_back(v[ipk:], cmod[ipk:], tolerance=opts["snap_back_tolerance"])
    mask = sim.specimen_mask
    m = {
        "D_mm": D * 1e3,
        "thickness_mm": L * 1e3,
        "particles": int(mask.sum()),
        "sigma_max_MPa": float(sigma[ipk]) / 1e6,
        "P_max_N": float(P[ipk]),
        "v_over_D_peak": float(v[ipk]) / D,
        "v_peak_mm": float(v[ipk]) * 1e3,
        "cmod_peak_mm": float(cmod[ipk]) * 1e3,
        "step_peak": step_peak,
        "v_over_D_end": float(v[-1]) / D,
        "sigma_end_MPa": float(sigma[-1]) / 1e6,
        "alpha_deg": alpha["alpha_deg"],
        "alpha": {**alpha, "unit_sigma": "MPa", "unit_cmod_over_D": opts["alpha_cmod_unit"],
                  "upper": opts["alpha_upper"], "lower": opts["alpha_lower"]},
        "snap_back": snap["snap_back"],
        "snap_back_dv_mm": snap["snap_back_dv_m"] * 1e3,
        "coordination_start": contacts.series_at(s["coordination"], 0),
        "coordination_peak": contacts.series_at(s["coordination"], ipk),
        "coordination_end": contacts.series_at(s["coordination"], -1),
        "broken_bonds_peak": int(s["broken_bonds"][ipk]),
        "broken_bonds_end": int(s["broken_bonds"][-1]),
    }
    # Bonds by kind and mode.
    b = sim.bonds
    if all(k in b for k in ("kind", "break_step", "break_mode")):
        m["broken_bonds_by"] = contacts.broken_counts(b["kind"], b["break_step"],
                                                      b["break_mode"], step_peak)
        m["bonds"] = int(b["kind"].size)
    # Energy.
    whole, band, rest = sim.energy, sim.energy_band, sim.energy_rest
    m["energy_shares_peak"] = energy.shares_at(whole, ipk) if whole else {}
    m["energy_shares_end"] = energy.shares_at(whole, -1) if whole else {}
    m["energy_W_peak_J"] = float(whole["W"][ipk]) if "W" in whole else math.nan
    m["energy_W_end_J"] = float(whole["W"][-1]) if "W" in whole else math.nan
    m["energy_absorbed_released_peak"] = energy.absorbed_released(band, rest, ipk)
    m["energy_absorbed_released_end"] = energy.absorbed_released(band, rest, -1)
    resid = energy.residual_stats(whole, ipk)
    m["energy_residual_peak"], m["energy_residual_end"] = resid["peak"], resid["end"]
    m["energy_residual_max"] = resid["max"]
    m["energy_split_mismatch"] = energy.split_mismatch(whole, band, rest)
    m["band_width_mm"] = sim.band_width_m * 1e3
    # States, forces, FPZ and crack displacements from the snapshots.
    x0, y0 = sim.particles["x0"], sim.particles["y0"]
    strip = opts["fpz_strip_mm"] / 1e3
    states = {}
    for name in SNAPSHOT_STATES:
        index, shot = _state_index(sim, name, ipk)
        if index is None:
            continue
        states[name] = {"step": int(s["step"][index]), "P_N": float(P[index]),
                        "v_over_D": float(v[index]) / D, "cmod_mm": float(cmod[index]) * 1e3,
                        "snapshot": shot is not None}
        if shot is not None and {"fn", "contact_i", "contact_j"} <= set(shot.data):
            states[name]["forces"] = contacts.strong_forces(
                shot.data["fn"], shot.data["contact_i"], shot.data["contact_j"],
                sim.particles["phase"], fraction=opts["strong_force_fraction"])
    m["states"] = states
    for name in ("peak", "end"):
        m[f"forces_{name}"] = states.get(name, {}).get("forces", {})
    fpz_shot = sim.snapshots.get(opts["fpz_state"])
    m["fpz_state"] = opts["fpz_state"]
    jump = {"width_m": math.nan, "centre_m": math.nan, "left_m": math.nan, "right_m": math.nan,
            "jump_m": math.nan, "explained": math.nan, "particles": 0}
    if fpz_shot is not None and "ux" in fpz_shot.data:
        jump = fpz.fpz_from_jump(x0[mask], y0[mask], fpz_shot.data["ux"][mask], D,
                                 strip_m=strip, bin_m=opts["fpz_bin_mm"] / 1e3,
                                 threshold=opts["fpz_threshold"])
    else:
        log.warning("%s: no snapshot %r with ux; FPZ width is NaN", sim.path, opts["fpz_state"])
    m["fpz_width_mm"] = jump["width_m"] * 1e3
    m["fpz"] = {(k[:-2] + "_mm" if k.endswith("_m") else k):
                (val * 1e3 if k.endswith("_m") else val) for k, val in jump.items()}
    m["fpz"]["method"] = ("least-squares ramp fit of ux over the mid-height strip "
                          f"(height {opts['fpz_strip_mm']} mm, grid {opts['fpz_bin_mm']} mm, "
                          f"explained share >= {opts['fpz_threshold']}) at {opts['fpz_state']}")
    band_w = {"width_m": math.nan, "bonds": 0}
    if fpz_shot is not None and "bond_state" in fpz_shot.data and "i" in b:
        mx, my = _mid_bond_xy(sim)
        broken = np.asarray(fpz_shot.data["bond_state"]) > 0
        band_w = fpz.broken_bond_band(mx[broken], my[broken], strip_m=strip,
                                      q=opts["fpz_quantile"])
    m["fpz_bond_band_mm"] = band_w["width_m"] * 1e3
    m["fpz_bond_band_bonds"] = band_w["bonds"]
    crack = {}
    for name in SNAPSHOT_STATES:
        shot = sim.snapshots.get(name)
        if shot is None or not {"ux", "uy"} <= set(shot.data) or name not in states:
            continue
        c = fpz.crack_displacements(x0[mask], y0[mask], shot.data["ux"][mask],
                                    shot.data["uy"][mask], centre_m=jump["centre_m"],
                                    width_m=jump["width_m"], strip_m=strip)
        crack[name] = {"v_over_D": states[name]["v_over_D"],
                       "normal_mm": c["normal_m"] * 1e3, "tangential_mm": c["tangential_m"] * 1e3}
    m["crack_displacements"] = crack
    # Numerics.
    attrs = sim.attrs
    m["wall_s"] = float(attrs.get("wall_s", math.nan))
    m["particle_steps"] = float(attrs.get("particle_steps", math.nan))
    m["dt_s"] = float(attrs.get("dt", math.nan))
    m["steps"] = int(s["step"][-1])
    m["control"] = str(attrs.get("control", ""))
    m["loading_kind"] = str(attrs.get("loading_kind", ""))
    idx = _downsample(len(P), int(opts["curve_points"]), ipk)
    m["curves"] = {"v_over_D": (v[idx] / D).tolist(), "sigma_MPa": (sigma[idx] / 1e6).tolist(),
                   "P_N": P[idx].tolist(), "cmod_mm": (cmod[idx] * 1e3).tolist()}
    return m


def _clean(value):
    """JSON-safe copy: numpy scalars to Python, NaN and inf to None."""
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def flatten(metrics: dict, prefix: str = "") -> dict:
    """Scalar metrics as one flat mapping (``energy_shares_peak_elastic``); curves left out."""
    out = {}
    for key, value in metrics.items():
        name = f"{prefix}{key}"
        if key in ("curves",):
            continue
        if isinstance(value, dict):
            out.update(flatten(value, f"{name}_"))
        elif isinstance(value, (list, tuple)):
            continue
        else:
            out[name] = value
    return out


def write_metrics(metrics: dict, json_path, csv_path=None) -> tuple[Path, Path]:
    """Write ``metrics.json`` and its one-row CSV (default: same name, ``.csv``)."""
    json_path = Path(json_path)
    csv_path = Path(csv_path) if csv_path else json_path.with_suffix(".csv")
    clean = _clean(metrics)
    with atomic_path(json_path) as tmp:
        tmp.write_text(json.dumps(clean, indent=1, sort_keys=False) + "\n")
    row = flatten(clean)
    with atomic_path(csv_path) as tmp:
        with open(tmp, "w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=list(row))
            writer.writeheader()
            writer.writerow({k: ("" if v is None else v) for k, v in row.items()})
    return json_path, csv_path


def analyze_file(sim_path, json_path, config: dict | None = None, csv_path=None) -> dict:
    """Read ``sim_path``, compute the metrics, write them; return the metrics.

    Parameters
    ----------
    sim_path, json_path : path-like
        Input ``sim.h5`` and output ``metrics.json`` (a CSV row is written beside it).
    config : dict, optional
        The whole validated configuration (its ``analysis`` section is used).
    """
    from ctdem.config import defaults

    config = config or defaults()
    sim = load_sim(sim_path)
    metrics = analyze(sim, config["analysis"])
    metrics["sim_file"] = os.path.relpath(Path(sim_path).resolve(),
                                          Path(json_path).resolve().parent)
    metrics["sim_sha256"] = file_sha256(sim_path)
    metrics["ctdem_version"] = __version__
    metrics["analysis_options"] = dict(config["analysis"])
    write_metrics(metrics, json_path, csv_path)
    log.info("%s: D = %.1f mm, sigma_max = %.3f MPa, alpha = %.1f deg, FPZ = %.2f mm",
             json_path, metrics["D_mm"], metrics["sigma_max_MPa"], metrics["alpha_deg"],
             metrics["fpz_width_mm"])
    return metrics


def load_metrics(path) -> dict:
    """Read a ``metrics.json``; ``None`` values become NaN for the numeric keys."""
    path = Path(path)
    if not path.is_file():
        raise InputError(path, None, "metrics file not found", "run `ctdem analyze` first")
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise InputError(path, None, f"not valid JSON ({exc.msg})",
                         "regenerate it with `ctdem analyze`") from None
    for key in ("D_mm", "sigma_max_MPa"):
        if not isinstance(data.get(key), (int, float)):
            raise InputError(path, key, "missing or not a number",
                             "regenerate it with `ctdem analyze`")
    data["_path"] = str(path)
    return data
