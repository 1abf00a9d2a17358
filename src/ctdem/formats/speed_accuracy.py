"""Where the speed/accuracy study of the numerical knobs keeps its figures.

``benchmarks/trade`` writes ``speed_accuracy.csv`` (one row per setting) and, in a
``figures`` folder beside it, one ``pareto_<metric>.png`` per metric; the report shows the
table and each figure.  This module imports nothing heavy: the workflow calls
:func:`pareto_figures` while Snakemake parses the DAG.
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["PARETO_PREFIX", "pareto_figures", "pareto_metric"]

PARETO_PREFIX = "pareto_"


def pareto_figures(speed_csv) -> list[Path]:
    """The Pareto figures beside ``speed_accuracy.csv``, sorted by name.

    Parameters
    ----------
    speed_csv : path-like or None
        The study's table; None or empty gives no figures.

    Returns
    -------
    list of Path
        ``<folder of speed_csv>/figures/pareto_*.png``.
    """
    if not speed_csv:
        return []
    return sorted((Path(speed_csv).parent / "figures").glob(f"{PARETO_PREFIX}*.png"))


def pareto_metric(figure) -> str:
    """The metric a Pareto figure plots: ``pareto_sigma_max.png`` -> ``sigma_max``."""
    return Path(figure).stem[len(PARETO_PREFIX):]
