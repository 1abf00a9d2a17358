"""Numerical presets (fast, balanced, accurate) chosen from the measured speed/accuracy table.

The presets are not typed in: ``benchmarks/trade`` runs every setting of the numerical knobs
on a CT disc and on random discs (three seeds), writes the table ``trade.csv``, and
:func:`select_presets` picks from it, writing ``src/ctdem/dem/presets.yaml`` (with the
table's hash, the criteria and each preset's measured cost and error):

- ``accurate``: the cheapest setting whose sigma_max is within 1 % of the reference run,
  all its runs quasi-static (:mod:`ctdem.dem.guard`);
- ``balanced``: the cheapest within 3 %, all its runs quasi-static;
- ``fast``: the cheapest within 10 %; the table says whether it costs a tenth of
  ``accurate`` or less (``fast_meets_tenth``).

A single run of a brittle disc is chaotic after its first local failure (a round-off change
moves its sigma_max by several per cent, benchmarks/yade_crosscheck/result.md), so a setting
is judged by its errors over several specimens (seeds): each run against the reference run
of its own specimen, then per specimen kind the mean signed error ``m`` and its standard
error ``se = sd / sqrt(n)``.  "Within tol" means ``|m| + se <= tol`` for every kind: the
knob's systematic effect, shown at one standard error, not one lucky run.  "Cheapest" is
the largest mean speed-up over the reference (particle-steps of the reference over the
setting's, per specimen, then averaged).

A preset is a set of ``dem`` keys; :func:`apply_preset` puts them over the configuration
when ``dem.preset`` names one (``ctdem simulate --preset NAME``).
"""

from __future__ import annotations

import copy
import hashlib
import logging
import math
from pathlib import Path

import yaml

from ctdem.errors import InputError

__all__ = ["PRESETS_FILE", "load_presets", "apply_preset", "select_presets", "TOLERANCES",
           "write_presets"]

log = logging.getLogger(__name__)

PRESETS_FILE = Path(__file__).with_name("presets.yaml")
#: largest relative error in sigma_max of each preset
TOLERANCES = {"accurate": 0.01, "balanced": 0.03, "fast": 0.10}
#: presets whose runs must all be quasi-static by the guard's own flag (sim.h5
#: ``quasi_static``): an accurate or balanced preset must not trigger the inertia warning
QUASI_STATIC = ("accurate", "balanced")


def load_presets(path=None) -> dict:
    """The presets file: ``{"presets": {name: {"dem": {...}, ...}}, ...}``.

    Raises
    ------
    InputError
        No presets file (the trade study has not been run).
    """
    path = Path(path) if path else PRESETS_FILE
    if not path.is_file():
        raise InputError(path, None, "no presets file",
                         "run the trade study: snakemake -s benchmarks/trade/Snakefile -j2")
    with open(path) as fh:
        return yaml.safe_load(fh)


def apply_preset(config: dict, name=None, path=None) -> dict:
    """Put the ``dem`` keys of preset ``name`` (default ``dem.preset``) over ``config``.

    Parameters
    ----------
    config : dict
        Validated configuration (not changed).
    name : str, optional
        Preset; ``None`` takes ``config["dem"]["preset"]``; no preset: ``config`` unchanged.
    path : path-like, optional
        Presets file (default :data:`PRESETS_FILE`).

    Returns
    -------
    dict

    Raises
    ------
    InputError
        Unknown preset.
    """
    name = config["dem"].get("preset") if name is None else name
    if not name:
        return config
    presets = load_presets(path)["presets"]
    if name not in presets:
        raise InputError(None, "dem.preset", f"unknown preset {name!r}",
                         f"use one of {', '.join(sorted(presets))}")
    out = copy.deepcopy(config)
    out["dem"].update(presets[name]["dem"])
    out["dem"]["preset"] = name
    log.info("preset %s: %s", name, presets[name]["dem"])
    return out


def _mean(values):
    values = [v for v in values if v is not None and math.isfinite(v)]
    return sum(values) / len(values) if values else math.nan


def _error_bound(group):
    """``(bound, mean, se)`` of the signed errors of one setting, the worst specimen kind."""
    worst = (0.0, 0.0, 0.0)
    kinds = {}
    for r in group:
        kinds.setdefault(r.get("kind", "all"), []).append(r["err_sigma_max"])
    for errs in kinds.values():
        n = len(errs)
        mean = sum(errs) / n
        sd = math.sqrt(sum((e - mean) ** 2 for e in errs) / (n - 1)) if n > 1 else 0.0
        se = sd / math.sqrt(n)
        if abs(mean) + se >= worst[0]:
            worst = (abs(mean) + se, mean, se)
    return worst


def select_presets(rows, tolerances=None) -> dict:
    """Choose the presets from the rows of the trade table.

    Parameters
    ----------
    rows : list of dict
        One row per (setting, specimen) with ``setting``, ``specimen``, ``dem`` (the dem
        keys of the setting, a dict), ``selectable`` (bool: a pure dem setting, no repacking),
        ``quasi_static`` (bool, default True), ``kind`` (specimen kind, default one kind),
        ``speedup`` (reference particle-steps / this run's) and ``err_sigma_max``
        (relative, signed, against the reference run of the same specimen).
    tolerances : dict, optional
        Largest error bound ``|mean| + se`` per preset (default :data:`TOLERANCES`).

    Returns
    -------
    dict
        ``{name: {"setting", "dem", "speedup", "err_bound_sigma_max", "mean_err_sigma_max",
        "se_err_sigma_max", "max_err_sigma_max", "wall_s_mean", "specimens"}}`` and
        ``fast_meets_tenth`` (fast's speed-up at least 10 x accurate's).

    Raises
    ------
    InputError
        When no setting meets a tolerance.
    """
    tolerances = tolerances or TOLERANCES
    by = {}
    for row in rows:
        if not row.get("selectable", True):
            continue
        by.setdefault(row["setting"], []).append(row)
    summary = {}
    for setting, group in by.items():
        errs = [abs(r["err_sigma_max"]) for r in group]
        if any(not math.isfinite(e) for e in errs):
            continue
        bound, mean, se = _error_bound(group)
        summary[setting] = {"setting": setting, "dem": dict(group[0]["dem"]),
                            "quasi_static": all(bool(r.get("quasi_static", True))
                                                for r in group),
                            "speedup": _mean([r["speedup"] for r in group]),
                            "err_bound_sigma_max": bound, "mean_err_sigma_max": mean,
                            "se_err_sigma_max": se, "max_err_sigma_max": max(errs),
                            "wall_s_mean": _mean([r["wall_s"] for r in group]),
                            "specimens": len(group)}
    out = {}
    for name, tol in sorted(tolerances.items(), key=lambda kv: kv[1]):
        ok = [s for s in summary.values() if s["err_bound_sigma_max"] <= tol
              and (s["quasi_static"] or name not in QUASI_STATIC)]
        if not ok:
            raise InputError(None, "trade table", f"no setting within {tol:.0%} for {name}",
                             "add slower settings to the trade study")
        out[name] = max(ok, key=lambda s: (s["speedup"], -s["err_bound_sigma_max"]))
    out["fast_meets_tenth"] = bool(out["fast"]["speedup"] >= 10 * out["accurate"]["speedup"])
    return out


def write_presets(chosen: dict, table_path, path=None) -> Path:
    """Write the presets file from :func:`select_presets` (with the table's SHA-256)."""
    path = Path(path) if path else PRESETS_FILE
    digest = hashlib.sha256(Path(table_path).read_bytes()).hexdigest()
    doc = {"source": str(table_path), "table_sha256": digest,
           "criteria": {k: f"|mean error sigma_max| + standard error <= {v:.0%} on every "
                           "specimen kind, cheapest"
                        + (", quasi-static" if k in QUASI_STATIC else "")
                        for k, v in TOLERANCES.items()},
           "fast_meets_tenth": chosen["fast_meets_tenth"], "presets": {}}
    for name in TOLERANCES:
        c = chosen[name]
        doc["presets"][name] = {
            "setting": c["setting"], "dem": dict(c["dem"]),
            "measured": {"speedup_vs_reference": round(c["speedup"], 3),
                         "err_bound_sigma_max": round(c["err_bound_sigma_max"], 5),
                         "mean_err_sigma_max": round(c["mean_err_sigma_max"], 5),
                         "se_err_sigma_max": round(c["se_err_sigma_max"], 5),
                         "max_err_sigma_max": round(c["max_err_sigma_max"], 5),
                         "wall_s_mean": round(c["wall_s_mean"], 2), "specimens": c["specimens"]}}
    tmp = path.with_suffix(".tmp")
    tmp.write_text("# written by benchmarks/trade (select_presets); do not edit by hand\n"
                   + yaml.safe_dump(doc, sort_keys=False))
    tmp.replace(path)
    return path
