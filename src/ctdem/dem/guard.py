"""Guards around a run: what is checked before the first step and said after the last.

Before the run (:func:`before_run`, called by :func:`ctdem.dem.driver.run_scene`):

- **size**: a disc must hold at least ``dem.guard.min_particles_across`` mean specimen
  particle diameters across D and a CMOD gauge sphere on each side, else
  :class:`~ctdem.errors.InputError`;
- **memory**: the memory the run will use is predicted from the particle count
  (:func:`predict_memory_bytes`) and compared with ``dem.guard.memory_limit_gb`` (or the
  memory available); a run that would not fit is refused before anything is allocated;
- **inertial number**: ``I = (rate / D) d_mean sqrt(rho / T)`` (the strain rate of the disc
  times the particle size, over the speed of a stress wave that carries the tensile strength
  T of the matrix; rho times ``dem.mass_scaling``) is computed from the nominal loading rate; above
  ``dem.guard.max_inertial_number`` a warning is logged and the result is marked not
  quasi-static;
- **rate guard**: the number of steps the test will take is estimated from the strain at
  the peak of a disc of this material (``u_peak ~ peak_strain_factor D T / E``, per control:
  :data:`ctdem.dem.controls.CONTROLS`) and the rate;
  when it exceeds ``dem.max_steps`` the rate is raised until the test fits (never beyond the
  inertial-number limit: then the run is refused), so a very slow rate still finishes
  (switched on by ``dem.guard.rate_guard``; off, the run is only warned about).

After the run (:func:`annotate`, from the series in memory): ``inertial_number``,
``inertial_number_peak`` (from the measured top speed before the peak),
``kinetic_share_loading`` (median kinetic energy over external work along the rising branch), ``kinetic_share_peak`` (the same at the peak row),
``quasi_static``, ``rate_guard_factor`` and ``memory_predicted_bytes``, which the driver
writes as attributes of sim.h5, so the result itself says whether it is quasi-static.
"""

from __future__ import annotations

import copy
import logging
import math

import numpy as np

from ctdem.codes import KIND_TOP
from ctdem.dem.controls import CONTROLS, nominal_rate
from ctdem.errors import InputError
from ctdem.memory import available_bytes, largest_particles, predict_memory_bytes

__all__ = ["inertial_number", "predict_memory_bytes", "largest_particles",
           "estimate_steps", "before_run", "annotate",
           "GuardInfo", "check_size", "apply_rate_guard"]

log = logging.getLogger(__name__)

#: A whole test (to the stop criterion) over the displacement to the peak, an upper bound.
END_OVER_PEAK = 3.0
#: The rate guard aims at this fraction of dem.max_steps less (room for the estimate).
RATE_GUARD_MARGIN = 1.25
#: Kinetic energy above this share of the external work along the rising branch (median of
#: the output rows from LOADED_FROM P_max up to the peak): not quasi-static.  The row of the
#: peak itself is not a measure of the loading: a brittle disc releases a burst of kinetic
#: energy as bonds break (2.5 % of W at the peak row of a reference run at 0.0125 m/s whose
#: rising branch held 0.03 %, benchmarks/trade).
KINETIC_SHARE_LIMIT = 0.01
#: The rising branch is judged from this share of P_max on: below it the loading bodies bed
#: in, and a plate meeting the grains that stand out of a rough disc's pole knocks them about
#: (on the paper's random D = 74 mm disc at 0.05 m/s, E_k / W was 10-21 % while P < 0.3 P_max
#: and 0.2-2 % from 0.5 P_max to the peak: the bedding, not the loading rate).
LOADED_FROM = 0.5


class GuardInfo(dict):
    """What :func:`before_run` found (a dict: ``inertial_number``, ``rate_guard_factor``,
    ``memory_predicted_bytes``, ``quasi_static_nominal``)."""


def _guard(dem):
    return dem.get("guard") or {}


def _spec(scene):
    return scene.kind < KIND_TOP


def inertial_number(rate_m_s, diameter_m, d_mean_m, density_kg_m3, strength_pa) -> float:
    """Inertial number of a Brazilian test, ``I = (rate / D) d sqrt(rho / T)``.

    Parameters
    ----------
    rate_m_s : float
        Loading rate (top speed, or CMOD rate under CMOD control).
    diameter_m : float
        Disc diameter D.
    d_mean_m : float
        Mean particle diameter d.
    density_kg_m3 : float
    strength_pa : float
        Tensile strength T of the matrix bonds (the stress that matters at the peak).

    Returns
    -------
    float
        Dimensionless; ``I << 1`` is quasi-static.

    Examples
    --------
    >>> round(inertial_number(0.02, 0.025, 1e-3, 2600.0, 25e6), 9)
    8.158e-06
    """
    if not (diameter_m > 0 and d_mean_m > 0 and density_kg_m3 > 0 and strength_pa > 0):
        return math.inf
    return float(rate_m_s) / diameter_m * d_mean_m * math.sqrt(density_kg_m3 / strength_pa)


def _scene_inertial(scene, dem, material, rate=None):
    spec = _spec(scene)
    d_mean = 2.0 * float(np.mean(scene.r[spec]))
    rate = nominal_rate(dem) if rate is None else rate
    # mass scaling multiplies the density, hence the inertia the number measures
    rho = material["density_kg_m3"] * float(dem.get("mass_scaling", 1.0))
    return inertial_number(rate, _diameter(scene), d_mean, rho, material["matrix_T_MPa"] * 1e6)


def _diameter(scene):
    if scene.diameter_m > 0:
        return float(scene.diameter_m)
    spec = _spec(scene)
    return float(np.ptp(scene.y[spec]) + 2 * np.max(scene.r[spec]))


def estimate_steps(scene, dem, material, dt, rate=None) -> float:
    """Steps a test will take at most (to the stop criterion), from the peak strain.

    ``steps = END_OVER_PEAK * peak_strain_factor * D * T / E / (rate * dt)``, the factor of
    the control (:data:`ctdem.dem.controls.CONTROLS`).
    """
    rate = nominal_rate(dem) if rate is None else rate
    strain = material["matrix_T_MPa"] / (material["matrix_E_GPa"] * 1e3)
    u_peak = CONTROLS[dem["control"]].peak_strain_factor * _diameter(scene) * strain
    return END_OVER_PEAK * u_peak / (rate * dt)


def check_size(scene, minimum) -> float:
    """Refuse a specimen too small to be a Brazilian test; return particles across D.

    Raises
    ------
    InputError
        Fewer than ``minimum`` mean particle diameters across D, or no CMOD gauge sphere on
        one side when the specimen has a gauge.
    """
    spec = _spec(scene)
    if not np.any(spec):
        raise InputError(scene.source, "particles", "the specimen has no particles",
                         "check the specimen file")
    across = _diameter(scene) / (2.0 * float(np.mean(scene.r[spec])))
    if across < minimum:
        raise InputError(scene.source, "diameter_m",
                         f"specimen too small: {across:.1f} particle diameters across D, "
                         f"at least {minimum:g} needed",
                         "cut a larger disc or use finer particles "
                         "(or lower dem.guard.min_particles_across)")
    return across


def before_run(scene, config):
    """Check size and memory, warn about the inertial number (before anything is allocated).

    Parameters
    ----------
    scene : Scene
    config : dict
        Validated configuration; not changed.

    Returns
    -------
    GuardInfo

    Raises
    ------
    InputError
        Specimen too small or predicted memory above the limit.
    """
    dem, material = config["dem"], config["material"]
    g = _guard(dem)
    info = GuardInfo(rate_guard_factor=1.0)
    if g.get("min_particles_across"):
        info["particles_across"] = check_size(scene, g["min_particles_across"])
    need = predict_memory_bytes(scene.n, n_rows=min(dem["max_steps"] // dem["output_every_steps"]
                                                     + 1, 10**6), n_clusters=scene.n_clusters)
    limit = g.get("memory_limit_gb")
    limit_b = available_bytes() if limit is None else int(limit * 2**30)
    info["memory_predicted_bytes"] = need
    info["memory_limit_bytes"] = limit_b
    if need > limit_b:
        raise InputError(scene.source, "dem.guard.memory_limit_gb",
                         f"the run needs about {need / 2**30:.2f} GiB, {limit_b / 2**30:.2f} GiB "
                         f"available ({scene.n} particles; at most "
                         f"{largest_particles(limit_b)} fit)",
                         "cut a smaller disc, coarsen the matrix or run on a larger machine")
    log.info("memory predicted %.1f MiB (limit %.0f MiB)", need / 2**20, limit_b / 2**20)
    i_max = g.get("max_inertial_number", math.inf)
    inertial = _scene_inertial(scene, dem, material)
    info["inertial_number"] = inertial
    info["max_inertial_number"] = i_max
    info["quasi_static_nominal"] = bool(inertial <= i_max)
    if not info["quasi_static_nominal"]:
        log.warning("inertial number %.3g is above %.3g (dem.guard.max_inertial_number): the "
                    "loading rate is too high for a quasi-static test; the result will be "
                    "marked quasi_static = false", inertial, i_max)
    return info


def apply_rate_guard(state, config, info):
    """The rate guard: raise a rate too slow for ``dem.max_steps`` and reconfigure loading.

    Parameters
    ----------
    state : SimState
        Set up (its ``dt`` is the step of the run).
    config : dict
    info : GuardInfo
        From :func:`before_run`; updated.

    Returns
    -------
    dict
        ``config``, or a copy with the raised rate (``state``'s loading follows it).

    Raises
    ------
    InputError
        When the rate that fits would exceed ``dem.guard.max_inertial_number``.
    """
    from ctdem.dem import loading

    scene, dem, material = state.scene, config["dem"], config["material"]
    g = _guard(dem)
    i_max = info.get("max_inertial_number", math.inf)
    inertial = info["inertial_number"]
    dt_estimate = state.dt
    steps = estimate_steps(scene, dem, material, dt_estimate) if dt_estimate else 0.0
    info["steps_estimated"] = steps
    if steps > dem["max_steps"] and not g.get("rate_guard"):
        log.warning("the test may take up to %.3g steps > dem.max_steps %d and stop before "
                    "its end; raise dem.max_steps or switch on dem.guard.rate_guard",
                    steps, dem["max_steps"])
    if g.get("rate_guard") and dt_estimate:
        if steps > dem["max_steps"]:
            factor = RATE_GUARD_MARGIN * steps / dem["max_steps"]
            if inertial * factor > i_max:
                raise InputError(None, "dem.max_steps",
                                 f"the test needs about {steps:.3g} steps at this rate and "
                                 f"dem.max_steps is {dem['max_steps']}; the rate that fits "
                                 f"would give inertial number {inertial * factor:.3g} > "
                                 f"{i_max:g}", "raise dem.max_steps")
            config = copy.deepcopy(config)
            d = config["dem"]
            key = CONTROLS[d["control"]].rate_key
            d[key] = d[key] * factor
            d["servo_max_velocity_m_s"] = max(d["servo_max_velocity_m_s"],
                                              dem["servo_max_velocity_m_s"] * factor)
            info["rate_guard_factor"] = factor
            inertial *= factor
            loading.configure(state, d)
            info["inertial_number"] = inertial
            log.warning("rate guard: the test would take about %.3g steps > dem.max_steps %d; "
                        "loading rate raised %.3gx to %.4g m/s (inertial number %.3g)",
                        steps, dem["max_steps"], factor, d[key], inertial)
            info["quasi_static_nominal"] = bool(inertial <= i_max)
    return config


def annotate(series, energy, info, scene, config):
    """The guard's attributes of sim.h5, from the run's series (nothing is written).

    ``inertial_number_peak`` is computed from the mean top speed over the rows before the
    peak, ``kinetic_share_loading`` = the median of kinetic energy / W over the rows up to
    the peak with W > 0 and P >= :data:`LOADED_FROM` P_max (the loaded part of the rising
    branch), ``kinetic_share_peak`` = the same at the peak row;
    ``quasi_static`` is true when both inertial numbers are within
    ``dem.guard.max_inertial_number`` and ``kinetic_share_loading`` within
    :data:`KINETIC_SHARE_LIMIT`.

    Parameters
    ----------
    series : dict of str to (K,) ndarray
        ``t`` (s), ``P`` (N), ``v_top`` (m) of the output rows.
    energy : dict of str to (K,) ndarray
        ``W`` and ``kinetic`` (J) of the whole specimen at the same rows.
    info : GuardInfo
        From :func:`before_run` (and :func:`apply_rate_guard`).
    scene : Scene
    config : dict
        The configuration the run used.

    Returns
    -------
    dict
        The attributes: ``inertial_number``, ``inertial_number_peak``,
        ``kinetic_share_loading``, ``kinetic_share_peak``, ``quasi_static``,
        ``rate_guard_factor``, ``memory_predicted_bytes``.
    """
    dem, material = config["dem"], config["material"]
    P = np.asarray(series["P"], dtype=np.float64)
    t = np.asarray(series["t"], dtype=np.float64)
    v = np.asarray(series["v_top"], dtype=np.float64)
    ipk = int(np.argmax(P)) if P.size else 0
    rate_peak = float(v[ipk] - v[0]) / float(t[ipk] - t[0]) if ipk > 0 and t[ipk] > t[0] \
        else nominal_rate(dem)
    i_peak = _scene_inertial(scene, dem, material, rate=abs(rate_peak))
    W = np.asarray(energy["W"], dtype=np.float64)[:ipk + 1]
    ke = np.asarray(energy["kinetic"], dtype=np.float64)[:ipk + 1]
    share = float(ke[-1] / W[-1]) if W.size and W[-1] > 0 else 0.0
    loading = (W > 0) & (P[:ipk + 1] >= LOADED_FROM * P[ipk]) if P.size else W > 0
    share_loading = float(np.median(ke[loading] / W[loading])) if loading.any() else 0.0
    i_max = info.get("max_inertial_number", math.inf)
    qs = bool(info.get("quasi_static_nominal", True) and i_peak <= i_max
              and share_loading <= KINETIC_SHARE_LIMIT)
    attrs = {"inertial_number": float(info.get("inertial_number", math.nan)),
             "inertial_number_peak": i_peak, "kinetic_share_loading": share_loading,
             "kinetic_share_peak": share,
             "quasi_static": qs, "rate_guard_factor": float(info.get("rate_guard_factor", 1)),
             "memory_predicted_bytes": int(info.get("memory_predicted_bytes", 0))}
    if not qs:
        log.warning("not quasi-static: inertial number %.3g (peak %.3g, limit %.3g), kinetic "
                    "energy %.2g of W along the rising branch from %.1f P_max (median)",
                    attrs["inertial_number"],
                    i_peak, i_max, share_loading, LOADED_FROM)
    return attrs
