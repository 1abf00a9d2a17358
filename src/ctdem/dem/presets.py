"""Numerical presets (fast, balanced, accurate) chosen from the measured speed/accuracy table.

The presets are not typed in: ``benchmarks/trade`` runs every setting of the numerical knobs
on CT discs and on random discs (five packing seeds each; the candidate settings several
times per disc, round-off replicates, and once on each of many further seeds), writes the
table ``trade.csv``, and
:func:`select_presets` picks from it, writing ``src/ctdem/dem/presets.yaml`` (with the
table's hash, the criteria and each preset's measured cost and error):

- ``accurate``: the cheapest setting whose sigma_max is within 1 % of the converged value,
  all its runs quasi-static (:mod:`ctdem.dem.guard`);
- ``balanced``: the cheapest within 3 % and at least 3 times cheaper than ``accurate``'s
  setting, all its runs quasi-static;
- ``fast``: the cheapest within 10 % and at least 10 times cheaper than ``accurate``'s.

Each promise is judged per kind of disc (``ct``: cut from a CT slice's packing, ``random``:
a random mesostructure; the specimen file's ``mesostructure``).  A preset is the setting
that keeps its promise on every kind, else on the first kind any setting keeps it on; the
kinds it does not keep it on are its ``refuses`` list, and ``ctdem simulate`` refuses their
discs with that preset (:func:`refused_kind`) rather than return a number off by more than
the preset promises.  A preset no setting keeps anywhere refuses every disc.

A single run of a brittle disc is chaotic after its first local failure (a round-off change
moves its sigma_max by several per cent, benchmarks/yade_crosscheck/result.md), so a setting
is judged by its errors over several specimens (seeds): each specimen's row (the mean over
its replicates) against the reference's on the same specimen, then per specimen kind the
mean signed error ``m`` and its standard error ``se = sd / sqrt(n)``.  "Within tol" means
``|m| + se <= tol`` for every kind: the knob's systematic effect, shown at one standard
error, not one lucky run.  The reference is itself a run at a finite loading rate: its
own error against the converged (quasi-static) value, extrapolated over the study's rate
ladder (:mod:`ctdem.dem.rate_limit`), is composed with every setting's error and its
standard error added, so that each promise holds against the converged value, the
reference's included.  "Cheapest" is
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
           "MIN_SPEEDUP", "CRITERIA", "write_presets", "refused_kind"]

log = logging.getLogger(__name__)

PRESETS_FILE = Path(__file__).with_name("presets.yaml")
#: largest relative error in sigma_max of each preset
TOLERANCES = {"accurate": 0.01, "balanced": 0.03, "fast": 0.10}
#: least speed-up over the accurate preset's setting, on the same kind of disc
MIN_SPEEDUP = {"accurate": 1.0, "balanced": 3.0, "fast": 10.0}
#: presets whose runs must all be quasi-static by the guard's own flag (sim.h5
#: ``quasi_static``): an accurate or balanced preset must not trigger the inertia warning
QUASI_STATIC = ("accurate", "balanced")
#: each preset's promise in words (presets.yaml, the refusal's message)
CRITERIA = {name: f"|mean error sigma_max| + s.e. <= {tol:.0%}"
            + (f", >= {MIN_SPEEDUP[name]:g}x cheaper than accurate" if MIN_SPEEDUP[name] > 1
               else "")
            + (", quasi-static" if name in QUASI_STATIC else "")
            for name, tol in TOLERANCES.items()}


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
        Unknown preset, or one no setting of the trade study keeps (it refuses every disc).
    """
    name = config["dem"].get("preset") if name is None else name
    if not name:
        return config
    presets = load_presets(path)["presets"]
    if name not in presets:
        raise InputError(None, "dem.preset", f"unknown preset {name!r}",
                         f"use one of {', '.join(sorted(presets))}")
    if "all" in presets[name].get("refuses", []):
        refused_kind({"dem": {"preset": name}}, None, path)
    out = copy.deepcopy(config)
    out["dem"].update(presets[name]["dem"])
    out["dem"]["preset"] = name
    log.info("preset %s: %s", name, presets[name]["dem"])
    return out


def _mean(values):
    values = [v for v in values if v is not None and math.isfinite(v)]
    return sum(values) / len(values) if values else math.nan


def _kind_errors(group, reference_bias):
    """Per specimen kind: ``{kind: {"err_bound", "mean", "se", "speedup", "n"}}`` of one
    setting's signed errors against the converged value, and its speed-ups.

    The rows' errors are against the reference on the same specimen; the reference's own
    error against the converged value, ``reference_bias[kind] = {"bias", "se"}`` (none: 0),
    is composed with them, ``(1 + mean)(1 + bias) - 1``, and its standard error added in
    quadrature."""
    kinds = {}
    for r in group:
        kinds.setdefault(r.get("kind", "all"), []).append(r)
    out = {}
    for kind, runs in kinds.items():
        errs = [r["err_sigma_max"] for r in runs]
        n = len(errs)
        mean = sum(errs) / n
        sd = math.sqrt(sum((e - mean) ** 2 for e in errs) / (n - 1)) if n > 1 else 0.0
        se = sd / math.sqrt(n)
        ref = (reference_bias or {}).get(kind, {"bias": 0.0, "se": 0.0})
        mean_conv = (1.0 + mean) * (1.0 + ref["bias"]) - 1.0
        se_conv = math.hypot(se, (1.0 + mean) * ref["se"])
        out[kind] = {"err_bound": abs(mean_conv) + se_conv, "mean": mean_conv, "se": se_conv,
                     "n": n, "speedup": _mean([r["speedup"] for r in runs])}
    return out


def _summaries(rows, reference_bias=None) -> dict:
    """One summary per selectable setting whose errors are all finite."""
    by = {}
    for row in rows:
        if row.get("selectable", True):
            by.setdefault(row["setting"], []).append(row)
    summary = {}
    for setting, group in by.items():
        errs = [abs(r["err_sigma_max"]) for r in group]
        if any(not math.isfinite(e) for e in errs):
            continue
        summary[setting] = {"setting": setting, "dem": dict(group[0]["dem"]),
                            "quasi_static": all(bool(r.get("quasi_static", True))
                                                for r in group),
                            "speedup": _mean([r["speedup"] for r in group]),
                            "max_err_sigma_max": max(errs),
                            "wall_s_mean": _mean([r["wall_s"] for r in group]),
                            "specimens": len(group),
                            "kinds": _kind_errors(group, reference_bias)}
    return summary


def _meets(s, name, kind, accurate, tol) -> bool:
    """Whether setting summary ``s`` meets preset ``name``'s promise on ``kind``: its error
    bound within ``tol``, quasi-static where asked, and (balanced, fast) the speed-up over
    the accurate preset's setting on that kind."""
    k = s["kinds"].get(kind)
    if k is None or k["err_bound"] > tol:
        return False
    if name in QUASI_STATIC and not s["quasi_static"]:
        return False
    if name == "accurate":
        return True
    base = accurate["kinds"][kind]["speedup"] if accurate else math.nan
    return k["speedup"] >= MIN_SPEEDUP[name] * base


def _record(s, name, kinds, accurate, tol) -> dict:
    """The chosen setting with, per kind, whether it keeps the promise there."""
    met = {kind: _meets(s, name, kind, accurate, tol) for kind in kinds}
    worst = max((s["kinds"][k] for k in kinds if met[k]), key=lambda k: k["err_bound"])
    return {**{key: s[key] for key in ("setting", "dem", "speedup", "max_err_sigma_max",
                                       "wall_s_mean", "specimens")},
            "err_bound_sigma_max": worst["err_bound"], "mean_err_sigma_max": worst["mean"],
            "se_err_sigma_max": worst["se"],
            "kinds": {kind: {"met": met[kind], **{key: s["kinds"][kind][key] for key in
                                                  ("err_bound", "mean", "se", "speedup", "n")}}
                      for kind in kinds if kind in s["kinds"]},
            "refuses": [kind for kind in kinds if not met[kind]]}


def select_presets(rows, tolerances=None, kinds=None, reference_bias=None) -> dict:
    """Choose the presets from the rows of the trade table.

    Each preset is one setting: the cheapest that keeps the preset's promise on every
    specimen kind, else the cheapest that keeps it on the first kind that any setting keeps
    it on (kinds in the order the rows give them); the kinds where the chosen setting
    does not keep it are listed in ``refuses`` and :func:`apply_preset` refuses their
    discs.  The promise: ``|mean error| + se`` of sigma_max within the tolerance, quasi-static
    runs for accurate and balanced, and a speed-up of at least :data:`MIN_SPEEDUP` times
    the accurate setting's on the same kind.

    Parameters
    ----------
    rows : list of dict
        One row per (setting, specimen) with ``setting``, ``specimen``, ``dem`` (the dem
        keys of the setting, a dict), ``selectable`` (bool: a pure dem setting, no repacking),
        ``quasi_static`` (bool, default True), ``kind`` (specimen kind, default one kind),
        ``speedup`` (reference particle-steps / this run's), ``wall_s`` and
        ``err_sigma_max`` (relative, signed, against the reference run of the same specimen).
    tolerances : dict, optional
        Largest error bound ``|mean| + se`` per preset (default :data:`TOLERANCES`).
    kinds : list of str, optional
        The specimen kinds judged, first the one a preset is kept on when it cannot be kept
        on all (default: the rows' kinds in order of appearance).
    reference_bias : dict, optional
        Per kind, ``{"bias", "se"}``: the reference's relative error in sigma_max against
        the converged value and its standard error
        (:func:`ctdem.dem.rate_limit.reference_rate_bias`). Every error is then judged
        against the converged value. Default: the reference is taken as converged.

    Returns
    -------
    dict
        ``{name: {"setting", "dem", "speedup", "err_bound_sigma_max", "mean_err_sigma_max",
        "se_err_sigma_max", "max_err_sigma_max", "wall_s_mean", "specimens", "kinds",
        "refuses"}}`` (the error figures of the worst kind kept, against the converged
        value), ``fast_meets_tenth`` and ``reference_bias`` (as given, ``{}`` if none).
        A preset no setting keeps on any kind is ``None``: it refuses every disc.

    Raises
    ------
    InputError
        When no setting is within the accurate tolerance on any kind (no reference run).
    """
    tolerances = dict(TOLERANCES, **(tolerances or {}))
    kinds = list(kinds or dict.fromkeys(r.get("kind", "all") for r in rows))
    summary = _summaries([r for r in rows if r.get("kind", "all") in kinds], reference_bias)
    out, accurate = {}, None
    for name in ("accurate", "balanced", "fast"):
        tol = tolerances[name]
        meets = [[s for s in summary.values() if _meets(s, name, k, accurate, tol)]
                 for k in kinds]
        everywhere = [s for s in meets[0] if all(s in ok for ok in meets[1:])]
        pool = everywhere or next((ok for ok in meets if ok), [])
        if not pool:
            if name == "accurate":
                raise InputError(None, "trade table", f"no setting within {tol:.0%} for "
                                 f"{name}", "add slower settings to the trade study")
            out[name] = None
            continue
        best = max(pool, key=lambda s: (s["speedup"], -s["max_err_sigma_max"]))
        out[name] = _record(best, name, kinds, accurate, tol)
        if name == "accurate":
            accurate = best
    fast = out["fast"]
    out["fast_meets_tenth"] = bool(fast is not None and not fast["refuses"])
    out["reference_bias"] = dict(reference_bias or {})
    return out


def write_presets(chosen: dict, table_path, path=None) -> Path:
    """Write the presets file from :func:`select_presets` (with the table's SHA-256)."""
    path = Path(path) if path else PRESETS_FILE
    digest = hashlib.sha256(Path(table_path).read_bytes()).hexdigest()
    doc = {"source": str(table_path), "table_sha256": digest,
           "criteria": {k: CRITERIA[k] for k in TOLERANCES},
           "fast_meets_tenth": chosen["fast_meets_tenth"]}
    if chosen.get("reference_bias"):
        doc["reference_bias_sigma_max"] = {
            kind: {key: (round(v, 5) if isinstance(v, float) else v) for key, v in b.items()}
            for kind, b in chosen["reference_bias"].items()}
    doc["presets"] = {}
    for name in TOLERANCES:
        c = chosen[name]
        if c is None:
            doc["presets"][name] = {"setting": None, "dem": {}, "refuses": ["all"]}
            continue
        doc["presets"][name] = {
            "setting": c["setting"], "dem": dict(c["dem"]), "refuses": list(c["refuses"]),
            "measured": {"speedup_vs_reference": round(c["speedup"], 3),
                         "err_bound_sigma_max": round(c["err_bound_sigma_max"], 5),
                         "mean_err_sigma_max": round(c["mean_err_sigma_max"], 5),
                         "se_err_sigma_max": round(c["se_err_sigma_max"], 5),
                         "max_err_sigma_max": round(c["max_err_sigma_max"], 5),
                         "wall_s_mean": round(c["wall_s_mean"], 2), "specimens": c["specimens"],
                         "kinds": {kind: {key: (round(v, 5) if isinstance(v, float) else v)
                                          for key, v in k.items()}
                                   for kind, k in c.get("kinds", {}).items()}}}
    tmp = path.with_suffix(".tmp")
    tmp.write_text("# written by benchmarks/trade (select_presets); do not edit by hand\n"
                   + yaml.safe_dump(doc, sort_keys=False))
    tmp.replace(path)
    return path


def refused_kind(config: dict, kind, path=None) -> None:
    """Refuse a disc of mesostructure ``kind`` (``ct``, ``random``; None when the specimen
    file does not say) when ``dem.preset``'s measured promise does not hold on that kind (its
    ``refuses`` list; ``all`` when no setting keeps it anywhere).

    Raises
    ------
    InputError
        The preset refuses ``kind``: its error or its speed-up was not met on such discs.
    """
    name = config["dem"].get("preset")
    if not name:
        return
    preset = load_presets(path)["presets"].get(name, {})
    refuses = preset.get("refuses", [])
    if "all" in refuses or (kind is not None and kind in refuses):
        kind = kind if kind is not None else "these"
        measured = preset.get("measured", {}).get("kinds", {}).get(kind)
        found = (f"measured on {kind} discs: |mean error| + s.e. {100 * measured['err_bound']:.1f} "
                 f"%, speed-up {measured['speedup']:.1f}x the reference" if measured else
                 "no setting of the trade study keeps it")
        raise InputError(None, "dem.preset", f"preset {name!r} does not keep its promise "
                         f"({CRITERIA[name]}) on {kind} discs ({found}; benchmarks/trade)",
                         "use a slower preset (accurate) or none")
