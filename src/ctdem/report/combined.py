"""The size-effect table across samples: the replicates of every sample of a series, pooled.

Each sample of the samples sheet has its own report (:func:`ctdem.report.run`).  This module
writes the one table across them: the replicates of every sample of a series (the slices of
one scan, the samples of one material: the sheet's ``series`` column) pooled, per sweep point
and diameter, with the statistics of the report's size-effect table
(:data:`ctdem.report.tables.STATISTICS_QUANTITIES`, :func:`ctdem.report.statistics.summarize`)
over the replicates the report's fit takes (complete, of an accepted failure mode:
:attr:`ctdem.report.inputs.Specimen.fitted`); and one row per replicate saying which sample
and which slice it came from.
"""

from __future__ import annotations

import logging

import pandas as pd

from ctdem.formats.hdf5 import atomic_path
from ctdem.formats.metrics import load_metrics
from ctdem.formats.outputs import claim_outputs
from ctdem.report.inputs import Specimen
from ctdem.report.statistics import summarize
from ctdem.report.tables import STATISTICS_QUANTITIES, size_effect_table
from ctdem.sweep import COLUMNS

__all__ = ["ORIGIN_COLUMNS", "POINT_COLUMNS", "replicates_table", "pooled_table", "write_combined"]

log = logging.getLogger(__name__)

#: What a replicate came from, the first columns of :func:`replicates_table`.
ORIGIN_COLUMNS = ("series", "sample", "slice")
#: The sweep's point columns (:data:`ctdem.sweep.COLUMNS`), next where the replicates have them.
POINT_COLUMNS = tuple(COLUMNS.values())
#: The statistics of each quantity in :func:`pooled_table`, as ``<quantity>_<statistic>``.
_STATISTICS = {"n": "n", "mean": "mean", "sd": "sd", "se": "se", "ci95_low": "ci_low",
               "ci95_high": "ci_high"}


def _point_columns(entries) -> list[str]:
    """The sweep's point columns the entries carry."""
    return [key for key in POINT_COLUMNS if entries and key in entries[0]]


def replicates_table(entries, fit_modes) -> pd.DataFrame:
    """One row per replicate: where it came from, whether the fit takes it, its quantities.

    Parameters
    ----------
    entries : list of dict
        One per replicate: ``metrics`` (its metrics.json), ``series``, ``sample``, ``slice``
        (None for a 2-D image) and the sweep's point columns (``preset``, ``material``),
        the same keys in every entry.
    fit_modes : sequence of str
        The failure modes the fit takes (``report.fit_failure_modes``).

    Returns
    -------
    pandas.DataFrame
        ``series, sample, slice[, preset, material], fitted`` and the columns of
        :func:`ctdem.report.tables.size_effect_table`.
    """
    points = _point_columns(entries)
    specs = []
    for entry in entries:
        metrics = load_metrics(entry["metrics"])
        specs.append(Specimen(metrics.get("specimen") or f"D{metrics['D_mm']:g}", metrics,
                              None, tuple(fit_modes)))
    origins = pd.DataFrame([{key: entry[key] for key in (*ORIGIN_COLUMNS, *points)}
                            for entry in entries], columns=[*ORIGIN_COLUMNS, *points])
    origins["slice"] = origins["slice"].astype("Int64")
    origins["fitted"] = [spec.fitted for spec in specs]
    quantities = size_effect_table(specs) if specs else pd.DataFrame()
    return pd.concat([origins, quantities], axis=1)


def pooled_table(replicates) -> pd.DataFrame:
    """The size-effect table across samples: one row per series, sweep point and diameter.

    Parameters
    ----------
    replicates : pandas.DataFrame
        :func:`replicates_table`.

    Returns
    -------
    pandas.DataFrame
        ``series[, preset, material], D_mm, samples`` (the samples pooled, space-separated),
        ``slices`` (their slices, empty for 2-D images), ``replicates`` (all of them),
        ``fitted`` (those the statistics take), then ``<quantity>_<statistic>`` for every
        quantity of the report's size-effect table and ``n, mean, sd, se, ci95_low,
        ci95_high`` (Student t), over the fitted replicates, NaN values skipped.
    """
    keys = ["series", *[c for c in POINT_COLUMNS if c in replicates.columns], "D_mm"]
    rows = []
    for values, group in replicates.groupby(keys, sort=True):
        used = group[group["fitted"]]
        row = dict(zip(keys, values))
        row["samples"] = " ".join(dict.fromkeys(group["sample"]))
        row["slices"] = " ".join(str(s) for s in dict.fromkeys(group["slice"].dropna()))
        row["replicates"], row["fitted"] = len(group), len(used)
        for quantity in STATISTICS_QUANTITIES:
            summary = summarize(pd.to_numeric(used[quantity], errors="coerce"))
            for name, attribute in _STATISTICS.items():
                row[f"{quantity}_{name}"] = getattr(summary, attribute)
        rows.append(row)
    return pd.DataFrame(rows)


def write_combined(entries, size_effect_csv, replicates_csv, config) -> dict:
    """Write the size-effect table across samples and the table of replicates.

    Parameters
    ----------
    entries : list of dict
        As :func:`replicates_table`.
    size_effect_csv, replicates_csv : path-like
        The two CSVs (:func:`pooled_table`, :func:`replicates_table`).
    config : dict
        The validated configuration (``report.fit_failure_modes``).

    Returns
    -------
    dict
        ``size_effect`` and ``replicates``, the two tables.

    Raises
    ------
    InputError
        For a metrics file that is missing or malformed, or an output that is an input or
        cannot be written; nothing is written then.
    """
    claim_outputs([entry["metrics"] for entry in entries],
                  {"--size-effect": size_effect_csv, "--replicates": replicates_csv})
    replicates = replicates_table(entries, config["report"]["fit_failure_modes"])
    pooled = pooled_table(replicates)
    for frame, path in ((pooled, size_effect_csv), (replicates, replicates_csv)):
        with atomic_path(path) as tmp:
            frame.to_csv(tmp, index=False)
    log.info("%s: %d replicates of %d samples in %d rows", size_effect_csv, len(replicates),
             replicates["sample"].nunique() if len(replicates) else 0, len(pooled))
    return {"size_effect": pooled, "replicates": replicates}
