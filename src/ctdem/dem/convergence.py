"""The convergence study of a run: the same scene again at half the loading rate.

A quasi-static result does not depend on the loading rate: :func:`convergence_check`
reruns the scene at half the rate and reports the change in sigma_max (switched on by
``dem.guard.convergence_check`` or ``ctdem simulate --convergence-check``).
"""

from __future__ import annotations

import copy
import json
import logging
import math
from pathlib import Path

from ctdem.dem.driver import run_scene
from ctdem.dem.presets import apply_preset

__all__ = ["convergence_check", "convergence_attrs"]

log = logging.getLogger(__name__)


def convergence_check(scene, config, first, output, *, inputs=(), tolerance=0.01) -> dict:
    """The quasi-static check: rerun at half the loading rate, report the change in sigma_max.

    The preset (if any) is applied first, then the loading rate (top speed, CMOD rate and
    the servo's speed limit) is halved and the scene run again into
    ``<output stem>.half_rate.h5``; ``<output stem>.convergence.json`` gets both strengths
    and their relative change; :func:`convergence_attrs` gives the attributes
    ``convergence_change_sigma_max`` and ``convergence_ok`` (|change| <= ``tolerance``) of
    the first run's sim.h5.

    Parameters
    ----------
    scene : Scene
    config : dict
        Validated configuration of the first run.
    first : dict
        The first run's result (:func:`ctdem.dem.driver.run_scene`: ``p_max`` in N).
    output : path-like
        sim.h5 of the first run (the rerun and the JSON go beside it).
    inputs : sequence of path-like
        Provenance of the rerun.
    tolerance : float
        Largest relative change in sigma_max that passes (default 1 %, the accurate preset's).

    Returns
    -------
    dict
        ``sigma_max_MPa``, ``sigma_max_half_rate_MPa``, ``change``, ``tolerance``, ``ok``,
        ``half_rate_sim``.
    """
    # sigma = 2P/(pi D L) is defined once, in the analysis; imported here, where it is
    # used, so that importing the solver does not load the analysis package
    from ctdem.analysis.strength import nominal_stress

    output = Path(output)
    cfg = copy.deepcopy(apply_preset(config))
    cfg["dem"]["preset"] = None
    d = cfg["dem"]
    for key in ("velocity_m_s", "cmod_rate_m_s", "servo_max_velocity_m_s"):
        d[key] = 0.5 * d[key]
    d["max_steps"] = 2 * d["max_steps"]
    d.setdefault("guard", {})["convergence_check"] = False
    half = output.with_name(output.stem + ".half_rate.h5")
    second = run_scene(scene, cfg, half, inputs=inputs)
    s1, s2 = (float(nominal_stress(float(run["p_max"]), scene.diameter_m, scene.thickness_m))
              for run in (first, second))
    change = (s1 - s2) / s2 if s2 > 0 else math.inf
    result = {"sigma_max_MPa": s1 / 1e6, "sigma_max_half_rate_MPa": s2 / 1e6,
              "change": change, "tolerance": tolerance, "ok": bool(abs(change) <= tolerance),
              "half_rate_sim": str(half)}
    path = output.with_name(output.stem + ".convergence.json")
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(result, indent=2))
    tmp.replace(path)
    (log.info if result["ok"] else log.warning)(
        "convergence check: sigma_max %.4g MPa, at half the rate %.4g MPa: change %+.2f %% "
        "(tolerance %.1f %%)", s1 / 1e6, s2 / 1e6, 100 * change, 100 * tolerance)
    return result


def convergence_attrs(result) -> dict:
    """The root attributes of the first run's sim.h5 from :func:`convergence_check`'s result."""
    return {"convergence_change_sigma_max": result["change"], "convergence_ok": result["ok"]}
