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

import logging
import os
from pathlib import Path

from ctdem import __version__
from ctdem.analysis.metrics import analyze
from ctdem.formats.hdf5 import file_sha256
from ctdem.formats.metrics import write_metrics
from ctdem.formats.sim import load_sim

__all__ = ["analyze_file"]


log = logging.getLogger(__name__)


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
