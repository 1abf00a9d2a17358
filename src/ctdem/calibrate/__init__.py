"""Stage ``calibrate``: the micro-parameters whose virtual tests meet macroscopic targets.

:func:`run` (``ctdem calibrate``, rule ``calibrate``) builds a rectangle of the study's
meso-structure (:mod:`ctdem.calibrate.source`: cut from ``assembly.h5``, packed at random,
or a regular lattice, :mod:`ctdem.calibrate.rectangle`), puts it through uniaxial tension and
compression tests between clamped, bonded platens (:mod:`ctdem.calibrate.virtual`), measures
E, nu, f_t and f_c with their strain windows (:mod:`ctdem.calibrate.measure`,
:mod:`ctdem.calibrate.response`), and for a splitting-strength target runs the study's own
Brazilian disc (:mod:`ctdem.calibrate.splitting`); it moves ``E_c``, ``ks/kn``, ``T`` and
``C`` until every target of ``calibrate.targets`` is met (:mod:`ctdem.calibrate.search`,
scipy's Brent root finder where the model's scalings leave a root to find), and writes
``calibration.yaml`` (:mod:`ctdem.formats.calibration`): a ``material`` section a study takes
as its config, and the record of how it was found.  :mod:`ctdem.calibrate.closedform` holds the triangular
lattice's closed-form answers the tests are checked against.
"""

from __future__ import annotations

import datetime as _dt
import logging
import tempfile
import time

from ctdem.calibrate.closedform import triangular_elastic_constants, triangular_strengths
from ctdem.calibrate.measure import ELASTIC_WINDOW, measure
from ctdem.calibrate.rectangle import MIN_ACROSS, Rectangle, cut_rectangle, lattice_rectangle
from ctdem.calibrate.response import respond
from ctdem.calibrate.search import ITZ_OF, TARGET_CONFIG, calibrate, plan
from ctdem.calibrate.source import specimen_rectangle
from ctdem.calibrate.splitting import split, splitting_disc
from ctdem.calibrate.virtual import uniaxial

__all__ = ["run", "targets_from_config", "calibrate", "respond", "specimen_rectangle",
           "Rectangle", "lattice_rectangle", "cut_rectangle", "uniaxial", "measure",
           "triangular_elastic_constants", "triangular_strengths", "ELASTIC_WINDOW",
           "MIN_ACROSS"]

log = logging.getLogger(__name__)


def targets_from_config(cal: dict) -> dict:
    """The SI targets of ``calibrate.targets`` (those not null).

    Examples
    --------
    >>> targets_from_config({"targets": {"E_GPa": 30.0, "nu": None, "f_t_MPa": 3.0}})
    {'E_Pa': 30000000000.0, 'f_t_Pa': 3000000.0}
    """
    given = cal["targets"]
    return {key: given[name] * factor for key, (name, factor) in TARGET_CONFIG.items()
            if given.get(name) is not None}


def run(assembly, output, config, *, seed=None, source_name="config") -> dict:
    """Stage calibrate: find the micro-parameters and write ``calibration.yaml``.

    Parameters
    ----------
    assembly : path-like or None
        ``assembly.h5`` for ``calibrate.source: assembly``; None for ``random`` and
        ``lattice``.
    output : path-like
        ``calibration.yaml`` to write (:mod:`ctdem.formats.calibration`); nothing is written
        when the calibration fails.
    config : dict
        Validated configuration: ``calibrate`` (targets, specimen, search), ``material`` (the
        start of the search), ``dem`` (numerics of the tests), ``pack`` (random source).
    seed : int, optional
        Overrides ``pack.seed`` for the random source.
    source_name : str
        The configuration's name, for messages.

    Returns
    -------
    dict
        :func:`ctdem.calibrate.search.calibrate`'s result.

    Raises
    ------
    InputError
        Bad targets or parameters, a specimen too small for a virtual test, a target out of
        reach, or no convergence in ``calibrate.max_iterations`` tests; every test tried is
        logged first.
    """
    from ctdem import __version__
    from ctdem.formats.calibration import write_calibration
    from ctdem.formats.hdf5 import file_sha256
    from ctdem.formats.outputs import claim_outputs

    claim_outputs([assembly], {"-o": output})
    cal = config["calibrate"]
    targets = targets_from_config(cal)
    plan(targets, cal["parameters"], source_name)  # bad targets stop before any packing
    with tempfile.TemporaryDirectory(prefix="ctdem-calibrate-") as workdir:
        splitting = None
        if "f_st_Pa" in targets:
            disc = splitting_disc(config, assembly, workdir, seed=seed, source_name=source_name)
            log.info("calibrate: splitting test on the %s", disc.source)

            def splitting(config_at, index):
                return split(disc, config_at, index)
        rect = specimen_rectangle(config, assembly, seed=seed, source_name=source_name)
        log.info("calibrate: %s, %.4g x %.4g mm, %d particles, L %.4g mm; targets %s",
                 rect.source, 1e3 * rect.width_m, 1e3 * rect.height_m, rect.scene.n,
                 1e3 * rect.scene.thickness_m, targets)
        start = time.perf_counter()
        result = calibrate(rect, config, targets, parameters=cal["parameters"],
                           tolerance=cal["tolerance"], max_iterations=cal["max_iterations"],
                           steps_to_peak=cal["steps_to_peak"], source=source_name,
                           splitting=splitting)
    res = result["response"]
    moved = result["parameters"]
    found = {name: result["material"][name] for name in moved}
    found.update({ITZ_OF[n]: result["material"][ITZ_OF[n]] for n in moved if n in ITZ_OF})
    record = {
        "ctdem_version": __version__,
        "created_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
        "inputs": {str(assembly): file_sha256(assembly)} if assembly is not None else {},
        "source": rect.source,
        "specimen": {"width_m": res["width_m"], "height_m": res["height_m"],
                     "thickness_m": res["thickness_m"], "particles": res["particles"]},
        "targets": targets, "tolerance": cal["tolerance"], "parameters": moved,
        "micro_parameters": found,
        "start": {name: config["material"][name] for name in found},
        "measured": {k: res[k] for k in ("E_Pa", "nu", "f_t_Pa", "f_c_Pa", "f_st_Pa")
                     if k in res},
        "misfit": result["misfit"], "how": res["how"],
        "tests": {mode: {k: v for k, v in test.items() if k not in ("mode",)}
                  for mode, test in res["tests"].items()},
        "history": result["history"],
    }
    if "splitting" in res["tests"]:
        disc_test = res["tests"]["splitting"]
        if disc_test["failure_mode"] != "central_split" or not disc_test["quasi_static"]:
            log.warning("calibrate: the splitting test at the values found is %s%s: its "
                        "strength is the one the study's runs would measure, not a valid "
                        "tensile splitting strength", disc_test["failure_mode"],
                        "" if disc_test["quasi_static"] else ", not quasi-static")
    write_calibration(output, result["material"], record)
    log.info("calibrate: %d tests in %.1f s; %s", len(result["history"]),
             time.perf_counter() - start,
             ", ".join(f"{k} {v:.5g}" for k, v in found.items()))
    return result
