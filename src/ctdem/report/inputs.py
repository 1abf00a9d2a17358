"""What the report is made from (:class:`ReportData`), read and checked before any output.

:func:`load_inputs` reads every metrics file and its simulation, the measured strengths,
the speed/accuracy table with its Pareto figures, the sample description, checks that
every other input file exists, and fits the size-effect law: a bad input raises
:class:`~ctdem.errors.InputError` here, before the report writes anything.
"""

from __future__ import annotations

import collections
import dataclasses
import logging
import math
from pathlib import Path

import numpy as np
import pandas as pd

from ctdem.analysis import failure
from ctdem.analysis.completeness import completeness
from ctdem.config import load_sample
from ctdem.errors import InputError
from ctdem.formats.metrics import load_metrics
from ctdem.formats.reference import read_reference
from ctdem.formats.sim import load_sim
from ctdem.formats.speed_accuracy import pareto_figures
from ctdem.report.reference import DROP, QUANTITIES
from ctdem.report.sizeeffect import fit_replicates
from ctdem.specimen.spares import replaced_by

__all__ = ["DEFAULT_FIT_MODES", "Specimen", "ReportData", "load_inputs", "load_specimens",
           "read_experiments", "read_table", "check_files", "fit_specimens", "stand_ins",
           "fit_note"]


log = logging.getLogger(__name__)

#: The failure modes the size-effect fit takes unless ``report.fit_failure_modes`` says
#: otherwise: a Brazilian test measures the tensile strength only when the disc splits.
DEFAULT_FIT_MODES = ("central_split",)


@dataclasses.dataclass
class Specimen:
    """One simulated specimen as the report sees it.

    Attributes
    ----------
    label : str
        ``D50`` (with ``_2`` etc. for replicates).
    metrics : dict
        Its metrics.json.
    sim : ctdem.formats.sim.Sim or None
        The simulation, when it could be read.
    fit_modes : tuple of str
        The failure modes the size-effect fit takes (``report.fit_failure_modes``).
    """

    label: str
    metrics: dict
    sim: object = None
    fit_modes: tuple = DEFAULT_FIT_MODES

    @property
    def D_mm(self) -> float:
        return float(self.metrics["D_mm"])

    @property
    def completeness(self) -> dict:
        """``stop_reason``, ``complete`` and ``complete_from`` as metrics.json says; a file
        written before ``ctdem analyze`` recorded them is judged from its curve of P
        (:func:`ctdem.analysis.completeness.completeness`)."""
        if "complete" in self.metrics:
            return {"stop_reason": self.metrics.get("stop_reason") or "unknown",
                    "complete": bool(self.metrics["complete"]),
                    "complete_from": self.metrics.get("complete_from", "stop_reason")}
        return completeness(None, (self.metrics.get("curves") or {}).get("P_N", []))

    @property
    def complete(self) -> bool:
        """Whether the run passed its peak and ended by the stop criterion."""
        return self.completeness["complete"]

    @property
    def failure_mode(self) -> str:
        """``central_split``, ``pole_crushing`` or ``mixed`` as metrics.json says; a file
        written before ``ctdem analyze`` recorded it is classified from its simulation
        (:func:`ctdem.analysis.failure.classify`), ``unclassified`` without one."""
        if "failure_mode" in self.metrics:
            return str(self.metrics["failure_mode"])
        bonds = getattr(self.sim, "bonds", {})
        if "step_peak" not in self.metrics or not {"i", "j", "break_step"} <= set(bonds):
            return failure.UNCLASSIFIED
        p = self.sim.particles
        return failure.classify(p["x0"], p["y0"], bonds["i"], bonds["j"], bonds["break_step"],
                                int(self.metrics["step_peak"]),
                                self.D_mm / 1e3)["failure_mode"]

    @property
    def mode_accepted(self) -> bool:
        """Whether its failure mode is one the size-effect fit takes."""
        return self.failure_mode in self.fit_modes

    @property
    def quasi_static(self) -> bool:
        """Whether the run was quasi-static by the solver's guard (metrics.json's
        ``quasi_static``; a file without the verdict counts as quasi-static)."""
        return self.metrics.get("quasi_static") is not False

    @property
    def fitted(self) -> bool:
        """Whether the size-effect fit takes it: complete, of an accepted failure mode, and
        quasi-static."""
        return self.complete and self.mode_accepted and self.quasi_static

    @property
    def mark(self) -> str:
        """``"(incomplete: max_steps)"`` for an incomplete run, ``"(pole_crushing)"`` for one of
        a failure mode the fit does not take, ``"(not quasi-static)"``, each that applies;
        else empty."""
        marks = [] if self.complete else [f"(incomplete: {self.completeness['stop_reason']})"]
        if not self.mode_accepted:
            marks.append(f"({self.failure_mode})")
        if not self.quasi_static:
            marks.append("(not quasi-static)")
        return " ".join(marks)

    @property
    def name(self) -> str:
        """The label with its mark, for legends and titles: ``D100 (incomplete: max_steps)``,
        ``D25 (pole_crushing)``."""
        return f"{self.label} {self.mark}" if self.mark else self.label


@dataclasses.dataclass
class ReportData:
    """Everything the tables, figures and pages of the report are made from.

    Attributes
    ----------
    specs : list of Specimen
        Sorted by D.
    config : dict
        The whole validated configuration.
    sample : dict
        The sample description (empty when none could be read).
    fit : ctdem.report.sizeeffect.SizeEffectFit or None
        The size-effect fit of the complete specimens of an accepted failure mode
        (:attr:`Specimen.fitted`); None below two diameters.
    experiments : pandas.DataFrame or None
        Measured strengths (``D_mm``, ``sigma_MPa``), when ``report.experiments_csv`` is set.
    reference : pandas.DataFrame or None
        Reference numbers to compare with (:func:`ctdem.formats.reference.read_reference`),
        when ``report.reference_csv`` is set.
    speed : pandas.DataFrame or None
        The speed/accuracy table, when ``report.speed_accuracy_csv`` is set.
    speed_figures : list of Path
        Its Pareto figures.
    extra_figures, input_tables : list of path-like
        Figures of the earlier stages; small CSVs for the inputs page.
    """

    specs: list
    config: dict
    sample: dict
    fit: object
    experiments: pd.DataFrame | None
    reference: pd.DataFrame | None
    speed: pd.DataFrame | None
    speed_figures: list
    extra_figures: list
    input_tables: list

    @property
    def incomplete(self) -> list:
        """The specimens whose run did not end by the stop criterion (left out of the fit)."""
        return [s for s in self.specs if not s.complete]

    @property
    def off_mode(self) -> list:
        """The specimens of a failure mode the fit does not take (left out of the fit)."""
        return [s for s in self.specs if not s.mode_accepted]

    @property
    def left_out(self) -> list:
        """The specimens the size-effect fit leaves out: incomplete, or of another mode."""
        return [s for s in self.specs if not s.fitted]

    @property
    def fit_note(self) -> str:
        """Which specimens the fit uses and which it leaves out, and why (:func:`fit_note`)."""
        return fit_note(self.specs, self.fit, stand_ins(self.specs, self.config))

    @property
    def options(self) -> dict:
        """The ``report`` section of the configuration."""
        return self.config["report"]

    @property
    def magnification(self):
        """Displacement magnification of the deformed specimens; None chooses it per state."""
        return self.options.get("magnification")

    @property
    def strong_force_fraction(self) -> float:
        """Share of the largest force of its sign above which a contact force is strong."""
        return self.config["analysis"]["strong_force_fraction"]


def load_inputs(metrics_paths, config, *, sims=None, extra_figures=(), input_tables=(),
                sample=None) -> ReportData:
    """Read and check every input of the report (see :func:`ctdem.report.run`).

    Raises
    ------
    InputError
        For any input that is missing or malformed.
    """
    options = config["report"]
    specs = load_specimens(metrics_paths, sims,
                           fit_failure_modes=options["fit_failure_modes"])
    experiments = None
    if options.get("experiments_csv"):
        experiments = read_experiments(options["experiments_csv"])
    reference = None
    if options.get("reference_csv"):
        reference = read_reference(options["reference_csv"], QUANTITIES, DROP)
    speed = None
    if options.get("speed_accuracy_csv"):
        speed = read_table(options["speed_accuracy_csv"], "report.speed_accuracy_csv")
    check_files([*extra_figures, *input_tables])
    if sample is None:
        sample = _sample_description(config)
    return ReportData(specs=specs, config=config, sample=sample,
                      fit=fit_specimens(specs, options["size_effect_model"]),
                      experiments=experiments, reference=reference, speed=speed,
                      speed_figures=pareto_figures(options.get("speed_accuracy_csv")),
                      extra_figures=list(extra_figures), input_tables=list(input_tables))


def _labels(D_values):
    """``D50`` per specimen (D rounded to mm, or to 0.1 mm below 10 mm); ``D50_2`` for the
    second specimen of the same label (replicates, seeds)."""
    bases = [f"D{D:.0f}" if D >= 10 else f"D{D:.1f}" for D in D_values]
    counts = collections.Counter(bases)
    seen = collections.Counter()
    labels = []
    for base in bases:
        seen[base] += 1
        labels.append(base if counts[base] == 1 else f"{base}_{seen[base]}")
    return labels


def load_specimens(metrics_paths, sims=None, *, fit_failure_modes=DEFAULT_FIT_MODES):
    """Read every metrics file and, where it can be found, its simulation.

    Parameters
    ----------
    metrics_paths : list of path-like
    sims : list of path-like, optional
        The simulations in the same order; by default each metrics file's ``sim_file``
        (relative to it), or ``sim.h5`` beside it.
    fit_failure_modes : sequence of str, optional
        The failure modes the size-effect fit takes (``report.fit_failure_modes``).

    Returns
    -------
    list of Specimen
        Sorted by D.

    Raises
    ------
    InputError
        For a missing or malformed metrics file, a ``sims`` list of another length, or a
        given simulation that cannot be read.
    """
    if not metrics_paths:
        raise InputError(None, "METRICS", "no metrics file given",
                         "pass one metrics.json per specimen")
    metrics = [load_metrics(p) for p in metrics_paths]
    if sims is not None and len(sims) != len(metrics):
        raise InputError(None, "--sims", f"{len(sims)} simulations for {len(metrics)} metrics",
                         "give one sim.h5 per metrics.json, in the same order")
    specs = []
    for k, m in enumerate(metrics):
        if sims is not None:
            sim = load_sim(sims[k])
        else:
            base = Path(m["_path"]).parent
            candidates = [base / m["sim_file"]] if m.get("sim_file") else []
            candidates.append(base / "sim.h5")
            path = next((c for c in candidates if c.is_file()), None)
            sim = load_sim(path) if path is not None else None
            if sim is None:
                log.warning("%s: simulation not found; its maps and series are left out",
                            m["_path"])
        specs.append(Specimen("", m, sim, tuple(fit_failure_modes)))
    specs.sort(key=lambda s: s.D_mm)
    names = [s.metrics.get("specimen") for s in specs]
    if all(names) and len(set(names)) == len(names):  # what made each: D45_a060_s0
        labels = names
    else:
        labels = _labels([s.D_mm for s in specs])
    for spec, label in zip(specs, labels):
        spec.label = label
    return specs


def read_experiments(path):
    """Measured strengths: a CSV with columns ``D_mm`` and ``sigma_MPa``."""
    path = Path(path)
    if not path.is_file():
        raise InputError(path, "report.experiments_csv", "file not found",
                         "give a CSV of D_mm, sigma_MPa or set report.experiments_csv: null")
    try:
        table = pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(path, None, f"not a readable CSV ({exc.__class__.__name__})",
                         "write columns D_mm, sigma_MPa") from None
    for col in ("D_mm", "sigma_MPa"):
        if col not in table.columns:
            raise InputError(path, col, "column missing", "write columns D_mm, sigma_MPa")
        if not pd.api.types.is_numeric_dtype(table[col]) or not np.all(table[col] > 0):
            raise InputError(path, col, "not all positive numbers", "give D in mm and sigma in MPa")
    return table


def read_table(path, field):
    """A CSV with a header row, shown as it is (``field``: the config key that named it)."""
    path = Path(path)
    if not path.is_file():
        raise InputError(path, field, "file not found", f"give an existing CSV or set {field}: null")
    try:
        return pd.read_csv(path)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(path, field, f"not a readable CSV ({exc.__class__.__name__})",
                         "write a CSV with a header row") from None


def check_files(paths):
    """Raise :class:`InputError` for the first of ``paths`` that is not a file."""
    for path in paths:
        if not Path(path).is_file():
            raise InputError(path, None, "file not found", "check the path given to the report")


def _sample_description(config) -> dict:
    """The sample description ``config["sample"]`` names; empty (with a warning) if none."""
    try:
        return load_sample(config["sample"])
    except InputError as exc:
        log.warning("no sample description for the inputs page: %s", exc)
        return {}


def fit_specimens(specs, model):
    """The size-effect fit of sigma_max against D (``report.size_effect_model``) over the
    complete specimens of an accepted failure mode (:attr:`Specimen.fitted`): an incomplete
    run's sigma_max is only a lower bound, and a disc that did not split from the centre did
    not measure the tensile strength.

    Returns
    -------
    ctdem.report.sizeeffect.SizeEffectFit or None
        None (with a warning) when the fitted specimens have fewer than two diameters.
    """
    used = [s for s in specs if s.fitted]
    if len(used) < len(specs):
        log.warning("size-effect fit: %s", _left_out_text(specs))
    if len({s.D_mm for s in used}) < 2:
        log.warning("fewer than two diameters among the complete specimens%s: no size-effect "
                    "fit", _mode_clause(specs))
        return None
    return fit_replicates([s.D_mm for s in used], [s.metrics["sigma_max_MPa"] for s in used],
                          model=model)


def _mode_clause(specs) -> str:
    """`` of failure mode central_split`` when the failure mode left a specimen out, else empty."""
    if all(s.mode_accepted for s in specs):
        return ""
    return f" of failure mode {' or '.join(specs[0].fit_modes)}"


def _left_out_text(specs):
    """How many specimens the fit leaves out, and why: incomplete, of another failure mode."""
    of = f"of {len(specs)} specimen{'s' if len(specs) > 1 else ''}"
    parts = []
    out = [s for s in specs if not s.complete]
    if out:
        names = ", ".join(f"{s.label} ({s.completeness['stop_reason']})" for s in out)
        parts.append(f"{len(out)} {of} left out as incomplete (the run ended before its stop "
                     f"criterion, so sigma_max is a lower bound): {names}")
    off = [s for s in specs if not s.mode_accepted]
    if off:
        names = ", ".join(f"{s.label} ({s.failure_mode})" for s in off)
        parts.append(f"{len(off)} {of} left out for their failure mode (the fit takes "
                     f"{', '.join(specs[0].fit_modes)}, report.fit_failure_modes; a disc that "
                     f"does not split from the centre does not measure the tensile strength): "
                     f"{names}")
    dynamic = [s for s in specs if not s.quasi_static]
    if dynamic:
        names = ", ".join(f"{s.label} (kinetic energy "
                          f"{100 * s.metrics.get('kinetic_share_loading', math.nan):.1f} % of W)"
                          for s in dynamic)
        parts.append(f"{len(dynamic)} {of} left out as not quasi-static (the solver's guard: "
                     "inertial number above dem.guard.max_inertial_number or kinetic energy "
                     "above 1 % of the external work along the rising branch): " + names)
    return "; ".join(parts)


def stand_ins(specs, config) -> dict[str, str]:
    """``{test: spare}``: the spare among ``specs`` that stands in for each test the fit
    leaves out (``specimen.spares``, :func:`ctdem.specimen.spares.replaced_by`)."""
    verdicts = {s.label: s.fitted for s in specs}
    return {test: spare for test, spare in replaced_by(config, verdicts).items()
            if spare in verdicts}


def fit_note(specs, fit, spares=None) -> str:
    """One sentence for the report: the specimens the fit uses, those left out and why, and
    the spares that stand in for them.

    Parameters
    ----------
    specs : list of Specimen
    fit : ctdem.report.sizeeffect.SizeEffectFit or None
        As :func:`fit_specimens` gave it.
    spares : dict, optional
        ``{test: spare}`` (:func:`stand_ins`).
    """
    used = [s for s in specs if s.fitted]
    if fit is None:
        diameters = len({s.D_mm for s in used})
        head = (f"No size-effect fit: {diameters} diameter{'' if diameters == 1 else 's'} "
                f"among the complete specimens{_mode_clause(specs)}, two are needed.")
    else:
        head = (f"Size-effect fit over {fit.points} complete specimen"
                f"{'' if fit.points == 1 else 's'}{_mode_clause(specs)} "
                f"({', '.join(s.label for s in used)}).")
    if len(used) == len(specs):
        return head
    note = f"{head} {_left_out_text(specs)}."
    if spares:
        pairs = ", ".join(f"{spare} for {test}" for test, spare in spares.items())
        note += f" Spares (specimen.spares) stand in for them: {pairs}."
    return note
