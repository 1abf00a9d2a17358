"""Stage 5, analyze: ``sim.h5 -> metrics.json`` (and a one-row CSV beside it).

:func:`run` is the stage's one entry point. :func:`.metrics.analyze` computes every metric of
one Brazilian test from a simulation, section by section (:data:`.metrics.SECTIONS`):
strength (:mod:`.strength`), whether the run is complete (:mod:`.completeness`), how it
failed (:mod:`.failure`: central split, pole crushing or mixed), fracture process zone and
crack displacements (:mod:`.fpz`), energy (:mod:`.energy`), bonds and contacts
(:mod:`.contacts`).
Key names follow DESIGN.md (``D_mm, particles, sigma_max_MPa, v_over_D_peak,
cmod_peak_mm, alpha_deg, fpz_width_mm, snap_back, coordination_{start,peak,end},
broken_bonds_{peak,end}, energy_shares_peak{...}, wall_s``) with more beside them
(``stop_reason, complete, complete_from``: how the run ended; ``failure_mode, failure``:
how the disc failed);
``v_over_D_*`` are plain ratios (not percent).
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

from ctdem import __version__
from ctdem.analysis.metrics import analyze
from ctdem.formats.hdf5 import file_sha256
from ctdem.formats.metrics import write_metrics
from ctdem.formats.outputs import claim_outputs
from ctdem.formats.sim import load_sim

__all__ = ["run"]


log = logging.getLogger(__name__)


def run(sim, metrics_json, config: dict, *, metrics_csv=None) -> dict:
    """Stage 5: read ``sim``, compute its metrics, write ``metrics_json``; return the metrics.

    Parameters
    ----------
    sim, metrics_json : path-like
        Input ``sim.h5`` and output ``metrics.json``.
    config : dict
        The whole validated configuration (its ``analysis`` section is used).
    metrics_csv : path-like, optional
        The one-row CSV; by default ``metrics_json`` with the suffix ``.csv``.

    Returns
    -------
    dict
        The metrics as written (before NaN became ``null``).
    """
    csv = metrics_csv if metrics_csv is not None else Path(metrics_json).with_suffix(".csv")
    claim_outputs([sim], {"-o": metrics_json, "metrics_csv": csv})
    metrics = analyze(load_sim(sim), config["analysis"])
    metrics["sim_file"] = os.path.relpath(Path(sim).resolve(),
                                          Path(metrics_json).resolve().parent)
    metrics["sim_sha256"] = file_sha256(sim)
    metrics["ctdem_version"] = __version__
    metrics["analysis_options"] = dict(config["analysis"])
    write_metrics(metrics, metrics_json, metrics_csv)
    log.info("%s: D = %.1f mm, sigma_max = %.3f MPa, alpha = %.1f deg, FPZ = %.2f mm",
             metrics_json, metrics["D_mm"], metrics["sigma_max_MPa"], metrics["alpha_deg"],
             metrics["fpz_width_mm"])
    return metrics
