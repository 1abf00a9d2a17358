"""Reference numbers (a paper's, an earlier study's) against the runs' replicates.

A reference row names a quantity of :data:`QUANTITIES`, the diameter it belongs to and its
value (``ctdem.formats.reference``).  :func:`reference_table` puts beside it the mean, the
number and the Student t 95 % interval of that quantity over the valid replicates of that
diameter (complete runs of an accepted failure mode, as the size-effect fit takes them:
:attr:`ctdem.report.inputs.Specimen.fitted`), their ratio to the reference and whether the
mean lies within :data:`AGREEMENT` of it.  The drop of sigma_max from ``D_mm`` to
``D_to_mm``, ``100 (1 - mean(D_to) / mean(D))`` per cent, has a percentile bootstrap
interval over the replicates of both diameters (:func:`ctdem.report.statistics.bootstrap_groups`).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ctdem.report.statistics import bootstrap_groups, percentile_interval, summarize

__all__ = ["QUANTITIES", "DROP", "AGREEMENT", "BOOTSTRAP_RESAMPLES", "reference_table"]


def _get(metrics, *path):
    value = metrics
    for key in path:
        value = (value or {}).get(key)
    return math.nan if value is None else float(value)


#: Each quantity a reference may give: its unit and how it is read from a run's metrics.json.
#: Strong forces are those above analysis.strong_force_fraction of the largest of their sign,
#: above-mean forces those above the mean of their sign (the reference paper's shares of
#: "strong" forces, 31-38 %, are of this size: its figures draw the forces above 50 % of the
#: largest, of which there are 0.2-1.4 % on ctdem's discs); the ITZ's broken bonds are those of
#: its kind in tension and shear by the end; the bonds broken up to the peak per 1000 particles
#: of the specimen compare discs of other sphere counts.  The largest compressive force is given of the
#: specimen's contacts and of every contact, the loaders' too (the statistic of a code that
#: keeps its loading bodies among the scene's particles).
QUANTITIES = {
    "sigma_max_MPa": ("MPa", lambda m: _get(m, "sigma_max_MPa")),
    "v_over_D_peak_percent": ("%", lambda m: 100.0 * _get(m, "v_over_D_peak")),
    "broken_bonds_end": ("bonds", lambda m: _get(m, "broken_bonds_end")),
    "broken_bonds_peak": ("bonds", lambda m: _get(m, "broken_bonds_peak")),
    "broken_bonds_peak_per_1000_particles": (
        "bonds / 1000 particles", lambda m: 1e3 * _get(m, "broken_bonds_peak")
        / _get(m, "particles")),
    "broken_bonds_itz_end": ("bonds", lambda m: _get(m, "broken_bonds_by", "itz_tension_end")
                             + _get(m, "broken_bonds_by", "itz_shear_end")),
    "coordination_start": ("-", lambda m: _get(m, "coordination_start")),
    "coordination_peak": ("-", lambda m: _get(m, "coordination_peak")),
    "coordination_end": ("-", lambda m: _get(m, "coordination_end")),
    "strong_compressive_peak_percent": (
        "%", lambda m: 100.0 * _get(m, "forces_peak", "strong_compressive_share")),
    "strong_tensile_peak_percent": (
        "%", lambda m: 100.0 * _get(m, "forces_peak", "strong_tensile_share")),
    "above_mean_compressive_peak_percent": (
        "%", lambda m: 100.0 * _get(m, "forces_peak", "above_mean_compressive_share")),
    "above_mean_tensile_peak_percent": (
        "%", lambda m: 100.0 * _get(m, "forces_peak", "above_mean_tensile_share")),
    "max_compressive_peak_N": ("N", lambda m: _get(m, "forces_peak", "max_compressive_N")),
    "max_compressive_with_loaders_peak_N": (
        "N", lambda m: _get(m, "forces_peak", "max_compressive_with_loaders_N")),
    "max_tensile_peak_N": ("N", lambda m: _get(m, "forces_peak", "max_tensile_N")),
    "elastic_share_peak_percent": (
        "%", lambda m: 100.0 * _get(m, "energy_shares_peak", "elastic")),
    "damping_share_peak_percent": (
        "%", lambda m: 100.0 * _get(m, "energy_shares_peak", "damping")),
    "removed_share_peak_percent": (
        "%", lambda m: 100.0 * _get(m, "energy_shares_peak", "removed")),
    "fpz_width_mm": ("mm", lambda m: _get(m, "fpz_width_mm")),
    "absorbed_over_released_peak": (
        "-", lambda m: _get(m, "energy_absorbed_released_peak", "ratio")),
    "absorbed_over_released_end": (
        "-", lambda m: _get(m, "energy_absorbed_released_end", "ratio")),
}
#: The quantity of a drop of sigma_max between two diameters (``D_mm`` to ``D_to_mm``), %.
DROP = "sigma_max_drop_percent"
#: A mean agrees with its reference when within this fraction of it.
AGREEMENT = 0.15
#: Bootstrap resamples of a drop's interval (fixed seed 0: the same table every time).
BOOTSTRAP_RESAMPLES = 2000


def _values(specs, D_mm, quantity):
    """The quantity over the valid replicates of diameter ``D_mm``."""
    read = QUANTITIES[quantity][1]
    return np.array([read(s.metrics) for s in specs
                     if s.fitted and math.isclose(s.D_mm, D_mm, rel_tol=1e-9)], dtype=float)


def _drop(groups):
    return 100.0 * (1.0 - np.mean(groups[1]) / np.mean(groups[0]))


def reference_table(specs, reference: pd.DataFrame) -> pd.DataFrame:
    """Each reference row against the runs: one row per reference row whose diameters the
    report has.

    Parameters
    ----------
    specs : list of ctdem.report.inputs.Specimen
    reference : pandas.DataFrame
        ``quantity``, ``D_mm``, ``D_to_mm`` (NaN but for a drop), ``value``, ``source``
        (:func:`ctdem.formats.reference.read_reference`).

    Returns
    -------
    pandas.DataFrame
        ``quantity``, ``unit``, ``D_mm``, ``D_to_mm``, ``reference``, ``n`` (valid replicates;
        of the smaller group for a drop), ``mean``, ``ci_low``, ``ci_high``, ``ratio`` (mean
        over reference), ``agrees`` (within :data:`AGREEMENT`), ``source``.

    Examples
    --------
    >>> from types import SimpleNamespace as S
    >>> runs = [S(fitted=True, D_mm=50.0, metrics={"sigma_max_MPa": v}) for v in (3, 4)]
    >>> ref = pd.DataFrame({"quantity": ["sigma_max_MPa"], "D_mm": [50.0],
    ...                     "D_to_mm": [float("nan")], "value": [3.5], "source": ["paper"]})
    >>> row = reference_table(runs, ref).iloc[0]
    >>> float(row["mean"]), float(row["ratio"]), bool(row["agrees"])
    (3.5, 1.0, True)
    """
    diameters = {s.D_mm for s in specs}
    rows = []
    for ref in reference.itertuples(index=False):
        drop = ref.quantity == DROP
        wanted = [ref.D_mm, ref.D_to_mm] if drop else [ref.D_mm]
        if not all(any(math.isclose(d, D, rel_tol=1e-9) for D in diameters) for d in wanted):
            continue
        if drop:
            groups = [_values(specs, d, "sigma_max_MPa") for d in wanted]
            n = min(g.size for g in groups)
            mean = _drop(groups) if n else math.nan
            low, high = (percentile_interval(bootstrap_groups(groups, _drop,
                                                              BOOTSTRAP_RESAMPLES, 0))
                         if n > 1 else (math.nan, math.nan))
            unit = "%"
        else:
            summary = summarize(_values(specs, ref.D_mm, ref.quantity))
            n, mean, low, high = summary.n, summary.mean, summary.ci_low, summary.ci_high
            unit = QUANTITIES[ref.quantity][0]
        ratio = mean / ref.value if ref.value else math.nan
        rows.append({"quantity": ref.quantity, "unit": unit, "D_mm": ref.D_mm,
                     "D_to_mm": ref.D_to_mm, "reference": ref.value, "n": n, "mean": mean,
                     "ci_low": float(low), "ci_high": float(high), "ratio": ratio,
                     "agrees": bool(abs(ratio - 1.0) <= AGREEMENT) if math.isfinite(ratio)
                     else False, "source": ref.source})
    return pd.DataFrame(rows, columns=["quantity", "unit", "D_mm", "D_to_mm", "reference", "n",
                                       "mean", "ci_low", "ci_high", "ratio", "agrees",
                                       "source"])
