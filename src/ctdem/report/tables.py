"""Tables of the report: size effect, fit, energy, contacts, numerics, inputs, curves.

Each function returns a :class:`pandas.DataFrame` with units in the column names;
:func:`report_tables` gathers them by name, the report writes each to ``tables/<name>.csv``
and shows the first on the PDF's first page.
"""

from __future__ import annotations

import math
import platform
from importlib import metadata

import pandas as pd

from ctdem.analysis.strength import nominal_stress
from ctdem.report.reference import reference_table
from ctdem.report.statistics import summarize

__all__ = ["report_tables", "size_effect_table", "size_effect_statistics_table", "fitted_specimens",
           "STATISTICS_QUANTITIES", "STATISTICS", "fit_table", "energy_table", "contacts_table",
           "numerics_table", "inputs_table", "curves_table", "versions"]

#: Columns of :func:`size_effect_table` summarised per diameter, in the order of the rows.
STATISTICS_QUANTITIES = ("sigma_max_MPa", "v_over_D_peak_percent", "alpha_deg", "fpz_width_mm",
                         "elastic_share_peak_percent", "damping_share_peak_percent",
                         "removed_share_peak_percent")
#: Statistics of each quantity (:class:`ctdem.report.statistics.Summary`), in row order.
STATISTICS = ("n", "mean", "sd", "se", "ci95_low", "ci95_high")


def _get(metrics, *keys, default=math.nan):
    value = metrics
    for key in keys:
        if not isinstance(value, dict) or value.get(key) is None:
            return default
        value = value[key]
    return value


def _pct(value):
    return 100.0 * value if isinstance(value, (int, float)) and math.isfinite(value) else math.nan


def report_tables(report) -> dict:
    """Every table of the report by name, in the order they are written.

    Parameters
    ----------
    report : ctdem.report.inputs.ReportData

    Returns
    -------
    dict of str to pandas.DataFrame
        ``size_effect_statistics``, ``size_effect``, ``size_effect_fit``, ``energy``,
        ``contacts``, ``numerics``, ``inputs``, ``reference`` and ``speed_accuracy`` (when
        the report has them), then ``curves_<label>`` per specimen.
    """
    specs = report.specs
    tables = {"size_effect_statistics": size_effect_statistics_table(specs),
              "size_effect": size_effect_table(specs),
              "size_effect_fit": fit_table(report.fit, specs),
              "energy": energy_table(specs), "contacts": contacts_table(specs),
              "numerics": numerics_table(specs),
              "inputs": inputs_table(report.sample, report.config, specs)}
    if report.reference is not None:
        tables["reference"] = reference_table(specs, report.reference)
    if report.speed is not None:
        tables["speed_accuracy"] = report.speed
    for spec in specs:
        tables[f"curves_{spec.label}"] = curves_table(spec)
    return tables


def _run_end(spec) -> dict:
    """The ``complete``, ``stop_reason``, ``failure_mode`` and ``quasi_static`` columns of a
    specimen's row."""
    verdict = spec.completeness
    return {"complete": verdict["complete"], "stop_reason": verdict["stop_reason"],
            "failure_mode": spec.failure_mode, "quasi_static": spec.quasi_static}


def size_effect_table(specs) -> pd.DataFrame:
    """One row per specimen: the quantities of the paper's size-effect study; ``complete``
    says whether the run ended by the stop criterion (else sigma_max is a lower bound)."""
    rows = []
    for s in specs:
        m = s.metrics
        by = m.get("broken_bonds_by") or {}
        rows.append({
            "specimen": s.label, "D_mm": m["D_mm"], **_run_end(s),
            "particles": m.get("particles"),
            "sigma_max_MPa": m["sigma_max_MPa"], "P_max_N": _get(m, "P_max_N"),
            "v_over_D_peak_percent": _pct(_get(m, "v_over_D_peak")),
            "cmod_peak_um": 1000 * _get(m, "cmod_peak_mm"),
            "alpha_deg": _get(m, "alpha_deg"), "snap_back": bool(m.get("snap_back")),
            "fpz_width_mm": _get(m, "fpz_width_mm"),
            "fpz_bond_band_mm": _get(m, "fpz_bond_band_mm"),
            "elastic_share_peak_percent": _pct(_get(m, "energy_shares_peak", "elastic")),
            "damping_share_peak_percent": _pct(_get(m, "energy_shares_peak", "damping")),
            "removed_share_peak_percent": _pct(_get(m, "energy_shares_peak", "removed")),
            "broken_bonds_peak": m.get("broken_bonds_peak"),
            "broken_bonds_end": m.get("broken_bonds_end"),
            "broken_itz_end": (by.get("itz_tension_end", 0) + by.get("itz_shear_end", 0))
            if by else math.nan,
            "coordination_start": _get(m, "coordination_start"),
            "coordination_peak": _get(m, "coordination_peak"),
            "coordination_end": _get(m, "coordination_end"),
            "wall_s": _get(m, "wall_s"),
        })
    return pd.DataFrame(rows)


def fitted_specimens(specs) -> list:
    """The specimens the size-effect fit and the per-diameter statistics use: the complete
    ones of an accepted failure mode (:attr:`ctdem.report.inputs.Specimen.fitted`, the one
    rule that :func:`ctdem.report.inputs.fit_specimens` applies too)."""
    return [s for s in specs if s.fitted]


def size_effect_statistics_table(specs) -> pd.DataFrame:
    """The size-effect table: per diameter (one column ``D<D>_mm`` each), the statistics
    :data:`STATISTICS` of each of :data:`STATISTICS_QUANTITIES` over the replicates the fit
    uses (:func:`fitted_specimens`), NaN values skipped (``n`` counts the finite ones);
    ``n = 1`` gives the mean only.  The first row, ``specimens``, counts the replicates."""
    used = fitted_specimens(specs)
    per_specimen = size_effect_table(used) if used else pd.DataFrame(columns=["D_mm"])
    diameters = sorted({float(s.D_mm) for s in specs})
    columns = {D: f"D{D:g}_mm" for D in diameters}
    rows = [{"quantity": "specimens", "statistic": "n",
             **{columns[D]: int((per_specimen["D_mm"] == D).sum()) for D in diameters}}]
    for quantity in STATISTICS_QUANTITIES:
        summaries = {D: summarize(pd.to_numeric(per_specimen.loc[per_specimen["D_mm"] == D,
                                                                 quantity], errors="coerce"))
                     if quantity in per_specimen else summarize([]) for D in diameters}
        for statistic in STATISTICS:
            key = {"ci95_low": "ci_low", "ci95_high": "ci_high"}.get(statistic, statistic)
            rows.append({"quantity": quantity, "statistic": statistic,
                         **{columns[D]: getattr(summaries[D], key) for D in diameters}})
    return pd.DataFrame(rows)


def fit_table(fit, specs) -> pd.DataFrame:
    """The size-effect fit parameters with their standard errors and bootstrap 95 %
    intervals, the fall of the law over the diameters, the weighting and the bootstrap in
    words, and the specimens fitted (:func:`fitted_specimens`)."""
    if fit is None:
        return pd.DataFrame(columns=["parameter", "value", "std_error", "ci95_low", "ci95_high",
                                     "unit", "model", "points", "rms_MPa", "weighting",
                                     "bootstrap", "specimens"])
    used = " ".join(s.label for s in fitted_specimens(specs))
    return pd.DataFrame([{**row, "weighting": fit.weighting, "bootstrap": fit.boot_note,
                          "specimens": used} for row in fit.rows()])


def energy_table(specs) -> pd.DataFrame:
    """Energy shares of W at the peak and the end, absorbed vs released, residual."""
    rows = []
    for s in specs:
        m = s.metrics
        row = {"specimen": s.label, "D_mm": m["D_mm"], "complete": s.complete,
               "failure_mode": s.failure_mode, "W_peak_J": _get(m, "energy_W_peak_J"),
               "W_end_J": _get(m, "energy_W_end_J")}
        for when in ("peak", "end"):
            for key, value in (m.get(f"energy_shares_{when}") or {}).items():
                row[f"{key}_share_{when}_percent"] = _pct(value)
            ar = m.get(f"energy_absorbed_released_{when}") or {}
            row[f"absorbed_{when}_J"] = _get(ar, "absorbed_J")
            row[f"released_{when}_J"] = _get(ar, "released_J")
            row[f"absorbed_over_released_{when}"] = _get(ar, "ratio")
        row["residual_max_percent"] = _pct(_get(m, "energy_residual_max"))
        row["band_width_mm"] = _get(m, "band_width_mm")
        rows.append(row)
    return pd.DataFrame(rows)


def contacts_table(specs) -> pd.DataFrame:
    """Broken bonds by kind and mode, where they broke (the failure mode's shares and crack),
    forces at the peak and the end, crack displacements."""
    rows = []
    for s in specs:
        m = s.metrics
        f = m.get("failure") or {}
        row = {"specimen": s.label, "D_mm": m["D_mm"], "complete": s.complete,
               "failure_mode": s.failure_mode,
               "central_share_peak_percent": _pct(_get(f, "central_share_peak")),
               "loader_share_peak_percent": _pct(_get(f, "loader_share_peak")),
               "crack_pole_to_pole": f.get("crack_pole_to_pole"),
               "opening_centre_mm": f.get("opening_centre_mm")}
        row.update({f"broken_{k}": v for k, v in (m.get("broken_bonds_by") or {}).items()})
        for when in ("peak", "end"):
            f = m.get(f"forces_{when}") or {}
            row[f"strong_compressive_{when}_percent"] = _pct(_get(f, "strong_compressive_share"))
            row[f"strong_tensile_{when}_percent"] = _pct(_get(f, "strong_tensile_share"))
            row[f"above_mean_compressive_{when}_percent"] = _pct(
                _get(f, "above_mean_compressive_share"))
            row[f"above_mean_tensile_{when}_percent"] = _pct(_get(f, "above_mean_tensile_share"))
            row[f"max_compressive_{when}_N"] = _get(f, "max_compressive_N")
            row[f"max_tensile_{when}_N"] = _get(f, "max_tensile_N")
            c = (m.get("crack_displacements") or {}).get(when) or {}
            row[f"crack_normal_{when}_um"] = 1000 * _get(c, "normal_mm")
            row[f"crack_tangential_{when}_um"] = 1000 * _get(c, "tangential_mm")
        rows.append(row)
    return pd.DataFrame(rows)


def numerics_table(specs) -> pd.DataFrame:
    """Speed and accuracy of each run: steps, dt, wall time, throughput, energy residual."""
    rows = []
    for s in specs:
        m = s.metrics
        wall, ps = _get(m, "wall_s"), _get(m, "particle_steps")
        rows.append({"specimen": s.label, "D_mm": m["D_mm"], **_run_end(s),
                     "particles": m.get("particles"), "control": m.get("control"),
                     "loading": m.get("loading_kind"),
                     "bond_capacity": m.get("bond_capacity", "radius_squared"),
                     "bearing_zone_mm": _get(m, "bearing_zone_mm", default=0.0),
                     "bearing_zone_bonds": m.get("bearing_zone_bonds", 0),
                     "dt_s": _get(m, "dt_s"), "steps": m.get("steps"), "particle_steps": ps,
                     "wall_s": wall,
                     "particle_steps_per_s": ps / wall if wall and wall > 0 else math.nan,
                     "energy_residual_max_percent": _pct(_get(m, "energy_residual_max")),
                     "energy_residual_end_percent": _pct(_get(m, "energy_residual_end")),
                     "snap_back": bool(m.get("snap_back"))})
    return pd.DataFrame(rows)


def versions() -> dict:
    """Versions of Python and the packages ctdem's results depend on."""
    out = {"python": platform.python_version()}
    for name in ("ctdem", "numpy", "numba", "scipy", "h5py", "matplotlib", "scikit-image",
                 "snakemake"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def _flat(prefix, value, out):
    if isinstance(value, dict):
        for k, v in value.items():
            _flat(f"{prefix}.{k}" if prefix else str(k), v, out)
    else:
        out.append((prefix, value))


def inputs_table(sample: dict | None, config: dict, specs) -> pd.DataFrame:
    """The inputs as ``section, key, value`` rows: sample, config sections (``segment`` only
    for a sample with an image, not a random mesostructure), runs, versions."""
    rows = []
    for key, value in (sample or {}).items():
        rows.append(("sample", key, " ".join(str(value).split())))
    sections = ("segment", "pack", "specimen", "material", "dem", "analysis", "report")
    for section in sections[1:] if (sample or {}).get("random") else sections:
        flat = []
        _flat("", config.get(section, {}), flat)
        rows.extend((section, k, v) for k, v in flat)
    for s in specs:
        m = s.metrics
        rows.append(("runs", s.label, f"D = {m['D_mm']:g} mm, {m.get('particles')} particles, "
                     f"L = {_get(m, 'thickness_mm'):g} mm, control {m.get('control') or 'n/a'}, "
                     f"dt = {_get(m, 'dt_s'):.3g} s, ended by "
                     f"{s.completeness['stop_reason']}{'' if s.complete else ' (incomplete)'}, "
                     f"failure mode {s.failure_mode}"))
    for k, v in versions().items():
        rows.append(("versions", k, v))
    return pd.DataFrame(rows, columns=["section", "key", "value"])


def curves_table(spec) -> pd.DataFrame:
    """The whole sigma-v/D and P-CMOD curve of one specimen (from its simulation if read)."""
    sim = spec.sim
    if sim is not None:
        D, L = sim.diameter_m, spec.metrics.get("thickness_mm", sim.thickness_m * 1e3) / 1e3
        s = sim.series
        return pd.DataFrame({"t_s": s["t"], "v_over_D": s["v_top"] / D,
                             "sigma_MPa": nominal_stress(s["P"], D, L) / 1e6, "P_N": s["P"],
                             "cmod_mm": s["cmod"] * 1e3, "broken_bonds": s["broken_bonds"],
                             "coordination": s["coordination"]})
    c = spec.metrics.get("curves") or {}
    return pd.DataFrame(c)
