"""The metrics of one simulation (:func:`analyze`), section by section (:data:`SECTIONS`).

Each section is a function of a :class:`Context` (the simulation, the analysis options and
what several sections share: D, L, the nominal stress, the peak, the named states, the
FPZ) that returns its metrics as a dict; :func:`analyze` merges them in the order of
:data:`SECTIONS`, which is the order of the keys in ``metrics.json``.  A new metric is one
such function and one entry of :data:`SECTIONS` (and its key in docs/file-formats.md).
"""

from __future__ import annotations

import functools
import json
import logging
import math
from pathlib import Path

import numpy as np

from ctdem.analysis import completeness, contacts, energy, failure, fpz, strength
from ctdem.errors import InputError
from ctdem.formats.sim import SNAPSHOT_STATES, Sim

__all__ = ["Context", "SECTIONS", "analyze"]


log = logging.getLogger(__name__)


class Context:
    """What the sections of the metrics read: one simulation and the analysis options.

    Parameters
    ----------
    sim : Sim
        As read by :func:`ctdem.formats.sim.load_sim`.
    options : dict
        The ``analysis`` section of the configuration, defaults filled in.

    Attributes
    ----------
    sim, options
        As given.
    diameter_m, thickness_m : float
        D, and L (``analysis.thickness_mm`` if set, else the simulation's), in m.
    series : dict of ndarray
        ``sim.series``.
    sigma_pa : ndarray
        Nominal stress 2P/(pi D L) over time, Pa.
    ipk, step_peak : int
        Series index and solver step of the peak.
    mask : ndarray of bool
        The specimen's particles (loading bodies left out).
    strip_m : float
        Height of the mid-height strip of the FPZ and crack measures, m.
    """

    def __init__(self, sim: Sim, options: dict):
        self.sim = sim
        self.options = options
        self.diameter_m = sim.diameter_m
        value = options.get("thickness_mm")
        self.thickness_m = sim.thickness_m if value is None else float(value) / 1000.0
        self.series = sim.series
        self.sigma_pa = strength.nominal_stress(self.series["P"], self.diameter_m,
                                                self.thickness_m)
        self.ipk = strength.peak_index(self.series["P"])
        self.step_peak = int(self.series["step"][self.ipk])
        self.mask = sim.specimen_mask
        self.strip_m = options["fpz_strip_mm"] / 1e3
        self._jumps = {}  # jump_at's fits, by state

    def state_index(self, name: str):
        """Series index and snapshot of a named state (snapshot None when not stored;
        index None for a state neither stored nor the peak or the end)."""
        snap = self.sim.snapshots.get(name)
        step = self.series["step"]
        if snap is not None and "step" in snap.attrs:
            return int(np.argmin(np.abs(step - int(snap.attrs["step"])))), snap
        return (self.ipk if name == "peak" else len(step) - 1 if name == "end" else None), snap

    @functools.cached_property
    def states(self) -> dict:
        """Each named state found: step, P, v/D, CMOD, whether a snapshot holds it, and the
        strong-force statistics where the snapshot has the contact forces."""
        s, D, opts = self.series, self.diameter_m, self.options
        P, v, cmod = s["P"], s["v_top"], s["cmod"]
        states = {}
        for name in SNAPSHOT_STATES:
            index, shot = self.state_index(name)
            if index is None:
                continue
            states[name] = {"step": int(s["step"][index]), "P_N": float(P[index]),
                            "v_over_D": float(v[index]) / D,
                            "cmod_mm": float(cmod[index]) * 1e3, "snapshot": shot is not None}
            if shot is not None and {"fn", "contact_i", "contact_j"} <= set(shot.data):
                states[name]["forces"] = contacts.strong_forces(
                    shot.data["fn"], shot.data["contact_i"], shot.data["contact_j"],
                    self.sim.particles["phase"], fraction=opts["strong_force_fraction"])
        return states

    @functools.cached_property
    def fpz_snapshot(self):
        """The snapshot of ``analysis.fpz_state``, or None."""
        return self.sim.snapshots.get(self.options["fpz_state"])

    def jump_at(self, state):
        """The jump of ux across mid-height at snapshot ``state`` (m,
        :func:`ctdem.analysis.fpz.fpz_from_jump` with the analysis options), fitted once per
        state; None when that snapshot has no ux.  The zone is vertical, or along the bonds
        broken by that state in the strip within D/4 of the vertical zone where that
        explains more (:func:`ctdem.analysis.fpz.zone_fit`): ``inclination_deg`` of the
        zone (0 vertical) and ``bonds_inclination_deg`` of the bonds (None with fewer than
        five)."""
        if state not in self._jumps:
            shot, mask, opts = self.sim.snapshots.get(state), self.mask, self.options
            jump = None
            if shot is not None and "ux" in shot.data:
                x0, y0 = self.sim.particles["x0"][mask], self.sim.particles["y0"][mask]
                mid_x, mid_y = self.broken_midpoints(shot)
                jump = fpz.zone_fit(x0, y0, shot.data["ux"][mask], self.diameter_m,
                                    bond_mid_x=mid_x, bond_mid_y=mid_y, strip_m=self.strip_m,
                                    bin_m=opts["fpz_bin_mm"] / 1e3,
                                    threshold=opts["fpz_threshold"])
            self._jumps[state] = jump
        return self._jumps[state]

    def broken_midpoints(self, shot):
        """Initial midpoints (m) of the bonds broken by snapshot ``shot``; (None, None)
        without bond states."""
        b = self.sim.bonds
        if "bond_state" not in shot.data or "i" not in b:
            return None, None
        x0, y0 = self.sim.particles["x0"], self.sim.particles["y0"]
        broken = np.asarray(shot.data["bond_state"]) > 0
        i, j = b["i"][broken], b["j"][broken]
        return 0.5 * (x0[i] + x0[j]), 0.5 * (y0[i] + y0[j])

    @functools.cached_property
    def fpz_jump(self) -> dict:
        """The displacement jump across the localized zone at the FPZ state, in m
        (:meth:`jump_at`); NaN when that snapshot has no ux."""
        jump = self.jump_at(self.options["fpz_state"])
        if jump is None:
            log.warning("%s: no snapshot %r with ux; FPZ width is NaN", self.sim.path,
                        self.options["fpz_state"])
            return {"width_m": math.nan, "centre_m": math.nan, "left_m": math.nan,
                    "right_m": math.nan, "jump_m": math.nan, "explained": math.nan,
                    "particles": 0, "located": False, "inclination_deg": 0.0,
                    "bonds_inclination_deg": None}
        return jump

    @functools.cached_property
    def end_opening_centre_m(self):
        """x of the crack's opening at mid-height at the end (m): the centre of the jump of
        ux on the ``end`` snapshot (:meth:`jump_at`); None when no snapshot has ux or no
        opening is located."""
        jump = self.jump_at("end")
        if jump is None or not jump["located"]:
            return None
        return jump["centre_m"]


def peak(c: Context) -> dict:
    """D, L, particles, the peak (sigma_max, P_max, v/D, v, CMOD, step) and the end."""
    D, L, s, ipk = c.diameter_m, c.thickness_m, c.series, c.ipk
    P, v, cmod, sigma = s["P"], s["v_top"], s["cmod"], c.sigma_pa
    return {
        "D_mm": D * 1e3,
        "thickness_mm": L * 1e3,
        "particles": int(c.mask.sum()),
        "sigma_max_MPa": float(sigma[ipk]) / 1e6,
        "P_max_N": float(P[ipk]),
        "v_over_D_peak": float(v[ipk]) / D,
        "v_peak_mm": float(v[ipk]) * 1e3,
        "cmod_peak_mm": float(cmod[ipk]) * 1e3,
        "step_peak": c.step_peak,
        "v_over_D_end": float(v[-1]) / D,
        "sigma_end_MPa": float(sigma[-1]) / 1e6,
    }


def completion(c: Context) -> dict:
    """How the run ended (``stop_reason``) and whether it is complete: it passed its peak and
    ended by the stop criterion (:func:`ctdem.analysis.completeness.completeness`)."""
    return completeness.completeness(c.sim.attrs.get("stop_reason"), c.series["P"])


def made_by(c: Context) -> dict:
    """What made the specimen: its name (the specimen file's, ``specimen_D45_a060_s0.h5``
    -> ``D45_a060_s0``) and its replicate, loading angle, packing seed and disc centre."""
    attrs = c.sim.attrs
    try:
        inputs = json.loads(attrs.get("inputs", "{}"))
    except (TypeError, json.JSONDecodeError):
        inputs = {}
    names = [Path(p).stem for p in inputs]
    name = next((n[len("specimen_"):] for n in names if n.startswith("specimen_")),
                names[0] if names else None)
    centre = attrs.get("center_m")
    return {"specimen": name,
            "replicate": int(attrs["replicate"]) if "replicate" in attrs else None,
            "angle_deg": float(attrs["angle_deg"]) if "angle_deg" in attrs else None,
            "seed": int(attrs["seed"]) if "seed" in attrs else None,
            "center_mm": None if centre is None else [1e3 * float(v) for v in centre]}


def brittleness(c: Context) -> dict:
    """The softening angle alpha (:func:`ctdem.analysis.strength.softening_angle`)."""
    opts = c.options
    alpha = strength.softening_angle(c.sigma_pa, c.series["cmod"], c.diameter_m,
                                     upper=opts["alpha_upper"], lower=opts["alpha_lower"],
                                     unit=opts["alpha_cmod_unit"])
    return {"alpha_deg": alpha["alpha_deg"],
            "alpha": {**alpha, "unit_sigma": "MPa", "unit_cmod_over_D": opts["alpha_cmod_unit"],
                      "upper": opts["alpha_upper"], "lower": opts["alpha_lower"]}}


def snap_back(c: Context) -> dict:
    """Whether the post-peak branch snaps back, and by how much v falls back."""
    s, ipk = c.series, c.ipk
    snap = strength.snap_back(s["v_top"][ipk:], s["cmod"][ipk:],
                              tolerance=c.options["snap_back_tolerance"])
    return {"snap_back": snap["snap_back"], "snap_back_dv_mm": snap["snap_back_dv_m"] * 1e3}


def coordination_and_bonds(c: Context) -> dict:
    """Coordination number at the start, peak and end; broken bonds at the peak and end."""
    s, ipk = c.series, c.ipk
    return {
        "coordination_start": contacts.series_at(s["coordination"], 0),
        "coordination_peak": contacts.series_at(s["coordination"], ipk),
        "coordination_end": contacts.series_at(s["coordination"], -1),
        "broken_bonds_peak": int(s["broken_bonds"][ipk]),
        "broken_bonds_end": int(s["broken_bonds"][-1]),
    }


def bonds_by_kind_and_mode(c: Context) -> dict:
    """Broken bonds by kind and mode up to the peak and after it; the number of bonds."""
    b = c.sim.bonds
    if not all(k in b for k in ("kind", "break_step", "break_mode")):
        return {}
    return {"broken_bonds_by": contacts.broken_counts(b["kind"], b["break_step"],
                                                      b["break_mode"], c.step_peak),
            "bonds": int(b["kind"].size)}


def failure_mode(c: Context) -> dict:
    """Central split, pole crushing or mixed, and the shares and crack behind it
    (:func:`ctdem.analysis.failure.classify`); ``unclassified`` without break steps."""
    b, p = c.sim.bonds, c.sim.particles
    if not all(k in b for k in ("i", "j", "break_step")):
        return {"failure_mode": failure.UNCLASSIFIED, "failure": {}}
    return failure.classify(p["x0"], p["y0"], b["i"], b["j"], b["break_step"], c.step_peak,
                            c.diameter_m, opening_centre_m=c.end_opening_centre_m)


def energy_balance(c: Context) -> dict:
    """Energy shares of W, W, absorbed against released, the residual, the band width."""
    sim, ipk = c.sim, c.ipk
    whole, band, rest = sim.energy, sim.energy_band, sim.energy_rest
    resid = energy.residual_stats(whole, ipk)
    return {
        "energy_shares_peak": energy.shares_at(whole, ipk) if whole else {},
        "energy_shares_end": energy.shares_at(whole, -1) if whole else {},
        "energy_W_peak_J": float(whole["W"][ipk]) if "W" in whole else math.nan,
        "energy_W_end_J": float(whole["W"][-1]) if "W" in whole else math.nan,
        "energy_absorbed_released_peak": energy.absorbed_released(band, rest, ipk),
        "energy_absorbed_released_end": energy.absorbed_released(band, rest, -1),
        "energy_residual_peak": resid["peak"],
        "energy_residual_end": resid["end"],
        "energy_residual_max": resid["max"],
        "energy_split_mismatch": energy.split_mismatch(whole, band, rest),
        "band_width_mm": sim.band_width_m * 1e3,
    }


def states_and_forces(c: Context) -> dict:
    """The named states, and the contact-force statistics at the peak and the end."""
    states = c.states
    return {"states": states,
            **{f"forces_{name}": states.get(name, {}).get("forces", {})
               for name in ("peak", "end")}}


def process_zone(c: Context) -> dict:
    """FPZ width from the displacement jump, its fit, and the broken bonds' band."""
    opts, jump, shot = c.options, c.fpz_jump, c.fpz_snapshot
    zone = {(k[:-2] + "_mm" if k.endswith("_m") else k): (val * 1e3 if k.endswith("_m") else val)
            for k, val in jump.items()}
    zone["method"] = ("least-squares ramp fit of ux over the mid-height strip "
                      f"(height {opts['fpz_strip_mm']} mm, grid {opts['fpz_bin_mm']} mm, "
                      f"explained share >= {opts['fpz_threshold']}; loose particles, off the "
                      f"fit by more than 6 robust sd and the jump, left out; vertical, or "
                      f"along the broken bonds in the strip where that explains more) at "
                      f"{opts['fpz_state']}")
    band_w = {"width_m": math.nan, "bonds": 0}
    mid_x, mid_y = c.broken_midpoints(shot) if shot is not None else (None, None)
    if mid_x is not None:
        band_w = fpz.broken_bond_band(mid_x, mid_y, strip_m=c.strip_m, q=opts["fpz_quantile"])
    return {"fpz_state": opts["fpz_state"], "fpz_width_mm": jump["width_m"] * 1e3, "fpz": zone,
            "fpz_bond_band_mm": band_w["width_m"] * 1e3, "fpz_bond_band_bonds": band_w["bonds"]}


def crack_displacements(c: Context) -> dict:
    """Crack opening and sliding across the localized zone at each stored state."""
    sim, mask, jump, states = c.sim, c.mask, c.fpz_jump, c.states
    x0, y0 = sim.particles["x0"], sim.particles["y0"]
    crack = {}
    for name in SNAPSHOT_STATES:
        shot = sim.snapshots.get(name)
        if shot is None or not {"ux", "uy"} <= set(shot.data) or name not in states:
            continue
        d = fpz.crack_displacements(x0[mask], y0[mask], shot.data["ux"][mask],
                                    shot.data["uy"][mask], centre_m=jump["centre_m"],
                                    width_m=jump["width_m"], strip_m=c.strip_m,
                                    slope=math.tan(math.radians(jump["inclination_deg"])))
        crack[name] = {"v_over_D": states[name]["v_over_D"],
                       "normal_mm": d["normal_m"] * 1e3, "tangential_mm": d["tangential_m"] * 1e3}
    return {"crack_displacements": crack}


def numerics(c: Context) -> dict:
    """Wall time, particle steps, time step, steps, control and loading of the run, whether
    it was quasi-static (the solver's guard, :func:`ctdem.dem.guard.annotate`: None for a
    file without the verdict), its bond capacity rule (material.bond_capacity; a file
    without it was made under radius_squared) and its bearing zones (strengthened bonds under
    the loaders: 0 mm, factor 1, 0 bonds when off)."""
    attrs = c.sim.attrs
    return {
        "quasi_static": bool(attrs["quasi_static"]) if "quasi_static" in attrs else None,
        "kinetic_share_loading": float(attrs.get("kinetic_share_loading", math.nan)),
        "inertial_number_peak": float(attrs.get("inertial_number_peak", math.nan)),
        "wall_s": float(attrs.get("wall_s", math.nan)),
        "particle_steps": float(attrs.get("particle_steps", math.nan)),
        "dt_s": float(attrs.get("dt", math.nan)),
        "steps": int(c.series["step"][-1]),
        "control": str(attrs.get("control", "")),
        "loading_kind": str(attrs.get("loading_kind", "")),
        "bond_capacity": str(attrs.get("bond_capacity", "radius_squared")),
        "bearing_zone_mm": 1e3 * float(attrs.get("bearing_zone_m", 0.0)),
        "bearing_zone_factor": float(attrs.get("bearing_zone_factor", 1.0)),
        "bearing_zone_bonds": int(attrs.get("bearing_zone_bonds", 0)),
    }


def curves(c: Context) -> dict:
    """The sigma-v/D and P-CMOD curves, downsampled to ``analysis.curve_points`` (peak kept)."""
    s, D, sigma = c.series, c.diameter_m, c.sigma_pa
    P, v, cmod = s["P"], s["v_top"], s["cmod"]
    n, points = len(P), int(c.options["curve_points"])
    idx = np.arange(n) if n <= points else np.unique(np.concatenate(
        [np.linspace(0, n - 1, points).round().astype(int), [c.ipk]]))
    return {"curves": {"v_over_D": (v[idx] / D).tolist(), "sigma_MPa": (sigma[idx] / 1e6).tolist(),
                       "P_N": P[idx].tolist(), "cmod_mm": (cmod[idx] * 1e3).tolist()}}


#: The sections of ``metrics.json``, in the order of its keys.
SECTIONS = [
    peak,
    completion,
    made_by,
    brittleness,
    snap_back,
    coordination_and_bonds,
    bonds_by_kind_and_mode,
    failure_mode,
    energy_balance,
    states_and_forces,
    process_zone,
    crack_displacements,
    numerics,
    curves,
]


def analyze(sim: Sim, options: dict | None = None) -> dict:
    """Every metric of one simulation: the sections of :data:`SECTIONS`, merged in order.

    Parameters
    ----------
    sim : Sim
        As read by :func:`ctdem.formats.sim.load_sim`.
    options : dict, optional
        The ``analysis`` section of the configuration (defaults filled by
        :func:`ctdem.config.load_config`).

    Returns
    -------
    dict
        JSON-ready metrics (NaN where an input was missing); see docs/file-formats.md.
        An incomplete run (``complete`` False) is logged as a WARNING naming the file and
        why: its sigma_max is a lower bound.

    Raises
    ------
    InputError
        When ``analysis.alpha_lower`` is not below ``analysis.alpha_upper``.
    """
    from ctdem.config import defaults

    opts = {**defaults()["analysis"], **(options or {})}
    if not opts["alpha_lower"] < opts["alpha_upper"]:
        raise InputError("config", "analysis.alpha_lower",
                         f"{opts['alpha_lower']} is not below alpha_upper {opts['alpha_upper']}",
                         "give 0 < alpha_lower < alpha_upper <= 1")
    context = Context(sim, opts)
    metrics = {}
    for section in SECTIONS:
        metrics.update(section(context))
    if not metrics["complete"]:
        log.warning("%s", completeness.incomplete_message(sim.path, metrics))
    return metrics
