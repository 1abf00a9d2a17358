"""The virtual uniaxial test of a rectangle: displacement control between clamped platens.

The bottom platen is fixed, the top one moves at a constant speed (down: compression, up:
tension; reached by a linear ramp over the first 5 % of ``steps_to_peak``) through the
solver's velocity control, with the ``dem`` section's damping, time step rule and mass
scaling (:func:`ctdem.dem.driver.prepare`).  The speed brings the specimen to about the
strain ``strain_scale`` in ``steps_to_peak`` steps: quasi-static when the
loading time is many wave transits (the run reports ``transits_to_scale``, the loading time
to ``strain_scale`` over the P-wave transit time ``H sqrt(rho / E_matrix)``).

Bonds with a sphere within ``grip_depth_widths`` widths of a platen get ``grip_factor``
times their strength (as the bearing zones of the Brazilian test): the clamped ends
concentrate stress at the corners, and the test measures the material between them.

Recorded every ``record_every`` steps (each row with how it is measured):

- ``stress_Pa``: mean of the forces on the two platens (N, positive in compression) over
  ``width L``;
- ``strain_axial``: the gauge's strain, ``(mean uy(upper band) - mean uy(lower band)) /
  (their initial distance)``, bands of the spheres whose centre lies within half a mean
  diameter of a quarter and three quarters of the height (away from the clamped ends);
- ``strain_lateral``: the least-squares slope of ux against the initial x over every
  sphere of the gauge section (between the bands), with the sign that makes it positive
  when the specimen bulges in compression or narrows in tension (so Poisson's ratio is its
  slope against ``strain_axial``): a grain a few millimetres across that turns as a rigid
  body at an edge moves a few spheres of the section, where it moved the mean of an edge
  row (0.45-1.38 on three strips of the sample's assembly, BENCHMARKS.md calibrate);
- ``strain_platen``: the platens' displacement over their initial distance;
- ``broken_bonds``.

All stresses and strains are positive in the test's sense (compression in a compression
test, tension in a tension test).
"""

from __future__ import annotations

import logging
import math

import numpy as np

from ctdem.codes import KIND_TOP
from ctdem.dem.driver import prepare
from ctdem.dem.layout import PRM_VELOCITY, SC_P, SC_P_BOTTOM
from ctdem.dem.presets import apply_preset
from ctdem.errors import InputError

__all__ = ["uniaxial", "MODES"]

log = logging.getLogger(__name__)

#: the direction of the top platen (+1 down) per test
MODES = {"compression": 1.0, "tension": -1.0}


def _gauge(rect):
    """Particle ids of the gauge: lower and upper bands, and the section between them."""
    s = rect.scene
    spec = s.kind < KIND_TOP
    d = 2.0 * float(np.mean(s.r[spec]))
    y0 = s.y.min()
    h = rect.height_m
    ids = np.flatnonzero(spec)
    lower = ids[np.abs(s.y[ids] - (y0 + 0.25 * h)) <= 0.5 * d]
    upper = ids[np.abs(s.y[ids] - (y0 + 0.75 * h)) <= 0.5 * d]
    section = ids[(s.y[ids] >= y0 + 0.25 * h) & (s.y[ids] <= y0 + 0.75 * h)]
    return lower, upper, section


def _check_grips(rect, depth_widths):
    """Refuse a rectangle whose strengthened grips would pass the gauge's bands.

    A band (within half a mean diameter of a quarter of the height) may lie in a grip, which
    changes no stiffness; a grip beyond it would put strengthened bonds in the gauge length.
    """
    s = rect.scene
    d = 2.0 * float(np.mean(s.r[s.kind < KIND_TOP]))
    if depth_widths * rect.width_m > 0.25 * rect.height_m + 0.5 * d:
        raise InputError(rect.source, "height_m", f"{rect.height_m * 1e3:.3g} mm is too "
                         f"small for a virtual test of width {rect.width_m * 1e3:.3g} mm: its "
                         f"grips ({depth_widths:g} width each) pass the gauge at a quarter "
                         "of the height", f"make the height at least "
                         f"{4 * depth_widths:g} times the width")


def _strengthen_grips(state, rect, depth_widths, factor) -> int:
    s = state.scene
    depth = depth_widths * rect.width_m
    near = (s.y >= s.y.max() - depth) | (s.y <= s.y.min() + depth)
    b = state.bonds
    grip = near[b["i"]] | near[b["j"]]
    b["tensile_strength"][grip] *= factor
    b["shear_cohesion"][grip] *= factor
    it = state.inter
    has = it["bond"] >= 0
    it["an"][has] = b["tensile_strength"][it["bond"][has]]
    it["as_"][has] = b["shear_cohesion"][it["bond"][has]]
    return int(np.count_nonzero(grip))


def uniaxial(rect, config, mode, *, strain_scale, steps_to_peak=10000, max_strain_scales=4.0,
             record_every=None, grip_depth_widths=1.0, grip_factor=10.0,
             stop_fraction=0.5, ramp_share=0.05) -> dict:
    """Run a uniaxial compression or tension test on a rectangle.

    Parameters
    ----------
    rect : Rectangle
        From :mod:`ctdem.calibrate.rectangle`.
    config : dict
        Validated configuration (``material``; ``dem``: ``damping``, ``dt_s``, ``dt_safety``,
        ``mass_scaling``, ``skin_factor``, a preset); the control is always velocity.
    mode : {"compression", "tension"}
    strain_scale : float
        A strain of the order of the peak strain: the speed reaches it in ``steps_to_peak``.
    steps_to_peak : int
        Steps to ``strain_scale``.
    max_strain_scales : float
        The test stops at ``max_strain_scales * strain_scale`` of platen strain, peak or not.
    record_every : int, optional
        Steps between rows (default ``steps_to_peak // 500``, at least 1).
    grip_depth_widths, grip_factor : float
        Strengthened grips (module docstring); ``grip_factor = 1`` turns them off.
    stop_fraction : float
        The test also stops once bonds broke and the stress fell below this share of its peak.
    ramp_share : float
        The platen's speed grows linearly to its value over the first ``ramp_share *
        steps_to_peak`` steps (set at each recorded row): started at full speed, the platen
        sends a stress wave whose front breaks bonds at a few per cent of the strength
        (measured on a 12 x 48 mm cut of the sample's assembly: a compression test stopped
        at step 140 of 10,000, its peak the wave's).

    Returns
    -------
    dict
        ``series`` (dict of (R,) ndarray: ``step``, ``stress_Pa``, ``strain_axial``,
        ``strain_lateral``, ``strain_platen``, ``broken_bonds``), ``mode``, ``dt_s``,
        ``platen_velocity_m_s``, ``transits_to_scale``, ``grip_bonds``, ``stop_reason``,
        ``width_m``, ``height_m``, ``thickness_m``, ``gauge_length_m``, ``gauge_width_m``,
        ``bonds`` (the state's bond table: ``kn, ks, tensile_strength, ...``).

    Raises
    ------
    InputError
        An unknown mode, grips that pass the gauge (a height under ``4 grip_depth_widths``
        widths), or a gauge band or side with no sphere.
    """
    if mode not in MODES:
        raise InputError(None, "mode", f"unknown test {mode!r}", f"use one of {sorted(MODES)}")
    _check_grips(rect, grip_depth_widths if grip_factor != 1.0 else 0.0)
    config = apply_preset(config)
    material = dict(config["material"], bearing_zone_mm=None)
    dem = dict(config["dem"], control="velocity")
    state = prepare(rect.scene, {"material": material, "dem": dem})
    grips = _strengthen_grips(state, rect, grip_depth_widths, grip_factor) \
        if grip_factor != 1.0 else 0
    lower, upper, section = _gauge(rect)
    if min(lower.size, upper.size) == 0 or section.size < 2:
        raise InputError(rect.source, "gauge", "a gauge band or its section holds no sphere",
                         "use a larger specimen")
    s = state.scene
    x0, y0 = s.x.copy(), s.y.copy()
    gauge_length = float(np.mean(y0[upper]) - np.mean(y0[lower]))
    x_centred = x0[section] - np.mean(x0[section])
    x_moment = float(x_centred @ x_centred)
    h = rect.height_m
    dt = state.dt
    v = MODES[mode] * strain_scale * h / (steps_to_peak * dt)
    c_wave = math.sqrt(config["material"]["matrix_E_GPa"] * 1e9 / material["density_kg_m3"])
    transits = steps_to_peak * dt / (h / c_wave) / math.sqrt(dem.get("mass_scaling", 1.0))
    every = record_every or max(1, steps_to_peak // 500)
    max_steps = int(max_strain_scales * steps_to_peak)
    sign = MODES[mode]
    top0 = float(y0[s.top[0]])
    rows = {k: [] for k in ("step", "stress_Pa", "strain_axial", "strain_lateral",
                            "strain_platen", "broken_bonds")}
    area = rect.width_m * s.thickness_m
    peak = 0.0
    reason = "max strain"
    ramp = max(1.0, ramp_share * steps_to_peak)
    while state.step < max_steps:
        state.prm[PRM_VELOCITY] = v * min(1.0, (state.step + 0.5 * every) / ramp)
        state.run(every)
        x, y = state.p["x"], state.p["y"]
        stress = sign * 0.5 * (state.sc[SC_P] + state.sc[SC_P_BOTTOM]) / area
        broken = int(np.count_nonzero(state.bonds["break_step"] >= 0))
        rows["step"].append(state.step)
        rows["stress_Pa"].append(stress)
        rows["strain_axial"].append(-sign * (np.mean(y[upper] - y0[upper])
                                             - np.mean(y[lower] - y0[lower])) / gauge_length)
        rows["strain_lateral"].append(sign * float(x_centred @ (x[section] - x0[section]))
                                      / x_moment)
        rows["strain_platen"].append(-sign * (float(y[s.top[0]]) - top0) / h)
        rows["broken_bonds"].append(broken)
        peak = max(peak, stress)
        if not math.isfinite(stress):
            raise InputError(rect.source, "dem", f"non-finite stress at step {state.step}",
                             "lower dem.dt_safety")
        if broken and stress < stop_fraction * peak:
            reason = f"stress below {stop_fraction:g} of its peak"
            break
    log.info("%s test: %d steps, peak %.4g Pa, %s, %d grip bonds, %.0f transits to the strain "
             "scale", mode, state.step, peak, reason, grips, transits)
    return {"series": {k: np.asarray(val) for k, val in rows.items()}, "mode": mode,
            "dt_s": dt, "platen_velocity_m_s": abs(v), "transits_to_scale": transits,
            "grip_bonds": grips, "stop_reason": reason, "width_m": rect.width_m,
            "height_m": h, "thickness_m": s.thickness_m, "gauge_length_m": gauge_length,
            "gauge_width_m": float(np.ptp(x0[section])), "bonds": state.bonds}
