"""The metrics of one simulation (:func:`analyze`): strength, brittleness, FPZ, energy, contacts."""

from __future__ import annotations

import logging
import math

import numpy as np

from ctdem.analysis import contacts, energy, fpz, strength
from ctdem.errors import InputError
from ctdem.formats.sim import SNAPSHOT_STATES, Sim

__all__ = ["analyze"]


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
