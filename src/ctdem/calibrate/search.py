"""Micro-parameters that meet macroscopic targets, from a few virtual tests.

Each target has the micro-parameter that moves it (:data:`TARGET_PARAMETER`): E the matrix
contact modulus ``E_c`` (``material.matrix_E_GPa``), nu the contact ratio ``ks/kn``
(``material.nu``), f_t the tensile bond strength ``T`` and f_c the shear cohesion ``C``; the
splitting strength f_st of a Brazilian disc (:mod:`ctdem.calibrate.splitting`), like f_t,
``T`` (one of the two at a time).  The ITZ keeps its ratios to the matrix (:data:`ITZ_OF`).
The search uses what the model guarantees (:mod:`ctdem.calibrate.response`: each uniaxial
test is similar to itself under a change of ``E_c`` and under a common scaling of ``T`` and
``C``; the splitting test runs at the study's rate and is not, so its updates are steps
repeated until the misfit is within the tolerance):

- E is proportional to ``E_c``, and nothing else depends on ``E_c``: after every test that
  misses E, ``E_c <- E_c E_target / E``, exactly;
- the strengths are proportional to ``T`` and ``C`` scaled together: with both among the
  parameters, after every test that misses the tensile target (f_t or f_st; else f_c) both
  are scaled by ``f_target / f``, exactly for the uniaxial tests; what is left is one
  number, ``C / T``, which sets ``f_c / f_t``;
- nu depends on ``ks/kn`` (and on the packing), not on ``E_c`` nor on the strength scale.

What remains is at most two one-dimensional roots, each found by :func:`scipy.optimize.brentq`
once a first guess has bracketed it: ``ks/kn`` for nu (the first guess from the triangular
lattice's ``nu = (1 - a)/(3 + a)`` scaled to the measured value), then ``log(C/T)`` for
``f_c/f_t`` (the guess takes f_c proportional to C and f_t to T, as in the lattice).  With
only one of ``T``, ``C`` among the parameters, its logarithm is the root instead.  A value
within the tolerance counts as a root, so Brent's method stops there.  Then every target is
checked at the parameters found (no new test when they are the search's last point: the
solver is deterministic); the whole repeats until it holds or ``calibrate.max_iterations``
tests have run.  A search whose points show its target barely moving with its parameter
says so in the log (:data:`UNFELT_ELASTICITY`).

Every test is one parameter set, logged on one line (parameters, measured values, misfit)
and kept in the history.  A target the model cannot reach (no sign change of the misfit up
to the bound of :data:`NU_C_BOUNDS` or :data:`CT_RATIO_BOUNDS`, or a parameter beyond its
schema bound) and a search that runs out of tests stop with an :class:`InputError`, after
the log of what was tried.
"""

from __future__ import annotations

import logging
import math

from scipy.optimize import brentq

from ctdem.calibrate.response import respond
from ctdem.errors import InputError

__all__ = ["calibrate", "plan", "TARGET_PARAMETER", "ITZ_OF", "NU_C_BOUNDS",
           "CT_RATIO_BOUNDS", "PARAMETER_BOUNDS", "UNFELT_ELASTICITY"]

log = logging.getLogger(__name__)

#: each target (SI, as :func:`ctdem.calibrate.response.respond` names it) and the
#: ``material`` key that moves it
TARGET_PARAMETER = {"E_Pa": "matrix_E_GPa", "nu": "nu", "f_t_Pa": "matrix_T_MPa",
                    "f_c_Pa": "matrix_C_MPa", "f_st_Pa": "matrix_T_MPa"}
#: the ITZ value that keeps its ratio to each matrix parameter
ITZ_OF = {"matrix_E_GPa": "itz_E_GPa", "matrix_T_MPa": "itz_T_MPa",
          "matrix_C_MPa": "itz_C_MPa"}
#: ``ks/kn`` searched for a nu target: 0.01 (almost central forces: a lattice's nu 0.329)
#: to 1 (ks = kn: nu 0)
NU_C_BOUNDS = (0.01, 1.0)
#: ``C/T`` searched for an ``f_c/f_t`` target (the paper's 5.6 well inside)
CT_RATIO_BOUNDS = (0.5, 50.0)
#: below this ``d log(measured) / d log(parameter)`` a search warns that its target fixes
#: the parameter only loosely (:func:`_warn_if_unfelt`)
UNFELT_ELASTICITY = 0.1
#: the schema's bounds of the parameters (``material`` section)
PARAMETER_BOUNDS = {"matrix_E_GPa": (0.0, 1000.0), "nu": (0.0, 1.0),
                    "matrix_T_MPa": (0.0, 10000.0), "matrix_C_MPa": (0.0, 10000.0)}
#: the config's name of each target (``calibrate.targets``) and its factor to SI
TARGET_CONFIG = {"E_Pa": ("E_GPa", 1e9), "nu": ("nu", 1.0), "f_t_Pa": ("f_t_MPa", 1e6),
                 "f_c_Pa": ("f_c_MPa", 1e6), "f_st_Pa": ("f_st_MPa", 1e6)}
_STRENGTHS = ("f_t_Pa", "f_c_Pa", "f_st_Pa")
#: the tensile strengths, each met by T (at most one of them a target)
_TENSILE = ("f_t_Pa", "f_st_Pa")
_PAIR = ("matrix_T_MPa", "matrix_C_MPa")


def plan(targets: dict, parameters, source="config") -> list:
    """The parameters a calibration moves: given, or those of the targets.

    Parameters
    ----------
    targets : dict
        SI targets (keys of :data:`TARGET_PARAMETER`).
    parameters : list of str or None
        ``calibrate.parameters``; None gives each target's parameter, and both ``T`` and
        ``C`` (scaled together) for a single strength target.
    source : str
        The configuration's name, for messages.

    Returns
    -------
    list of str
        In the order of :data:`PARAMETER_BOUNDS`.

    Raises
    ------
    InputError
        No target; both tensile targets (f_t and f_st); a target whose parameter is not
        listed; a listed parameter that no target moves (``T`` or ``C`` without its target
        is allowed when its partner's target is given: the two are then scaled together).
    """
    if not targets:
        raise InputError(source, "calibrate.targets", "no target given",
                         "give at least one of E_GPa, nu, f_t_MPa, f_c_MPa, f_st_MPa")
    if set(_TENSILE) <= set(targets):
        raise InputError(source, "calibrate.targets", "f_t_MPa and f_st_MPa are both given, "
                         "and T meets either (their ratio is the meso-structure's)",
                         "give one of them")
    needed = {TARGET_PARAMETER[key] for key in targets}
    if parameters is None:
        chosen = set(needed)
        if len(set(targets) & set(_STRENGTHS)) == 1:
            chosen |= set(_PAIR)
    else:
        chosen = set(parameters)
        missing = sorted(needed - chosen)
        if missing:
            raise InputError(source, "calibrate.parameters", f"{missing[0]} is not listed, "
                             "yet its target is given", f"add {missing[0]} (or leave "
                             "calibrate.parameters null)")
        strengths = set(targets) & set(_STRENGTHS)
        for name in sorted(chosen - needed):
            if not (name in _PAIR and strengths and set(_PAIR) <= chosen):
                raise InputError(source, "calibrate.parameters", f"no target moves {name}",
                                 "remove it, or give its target")
    return [name for name in PARAMETER_BOUNDS if name in chosen]


def _set(material: dict, name: str, value: float) -> dict:
    """``material`` with ``name`` at ``value`` and its ITZ value at the same ratio."""
    out = dict(material)
    if name in ITZ_OF:
        out[ITZ_OF[name]] = material[ITZ_OF[name]] * value / material[name]
    out[name] = float(value)
    return out


def _line(index, material, measured, misfit) -> str:
    """One log line: the parameters, the measured values and the misfit of each target."""
    params = (f"E_c {material['matrix_E_GPa']:.5g} GPa, ks/kn {material['nu']:.4g}, "
              f"T {material['matrix_T_MPa']:.5g} MPa, C {material['matrix_C_MPa']:.5g} MPa")
    units = {"E_Pa": ("E", 1e9, "GPa"), "nu": ("nu", 1.0, ""), "f_t_Pa": ("f_t", 1e6, "MPa"),
             "f_c_Pa": ("f_c", 1e6, "MPa"), "f_st_Pa": ("f_st", 1e6, "MPa")}
    values = ", ".join(f"{units[k][0]} {measured[k] / units[k][1]:.5g}{' ' if units[k][2] else ''}"
                       f"{units[k][2]}" for k in units if k in measured)
    fit = ", ".join(f"{units[k][0]} {100 * v:+.2f} %" for k, v in misfit.items())
    return f"calibrate test {index}: {params} -> {values}; misfit {fit}"


class _Trials:
    """The virtual tests tried: each runs, logs one line and joins the history."""

    def __init__(self, rect, config, targets, tolerance, max_iterations, steps_to_peak,
                 source, splitting=None):
        self.rect, self.config, self.targets = rect, config, targets
        self.tolerance, self.max_iterations = tolerance, max_iterations
        self.steps_to_peak, self.source = steps_to_peak, source
        self.splitting = splitting
        self.tests = tuple(mode for mode, keys in (("tension", _TENSILE),
                                                   ("compression", ("f_c_Pa",)))
                           if set(keys) & set(targets) or (mode == "compression"
                                                           and {"E_Pa", "nu"} & set(targets)))
        self.history = []
        self._last = None  # (material, result) of the last test: the solver is deterministic

    def __call__(self, material: dict) -> dict:
        if self._last is not None and self._last[0] == material:
            return self._last[1]  # the search's last point checked again: the same test
        if len(self.history) >= self.max_iterations:
            worst = max(self.history, key=lambda h: -max(map(abs, h["misfit"].values())))
            raise InputError(self.source, "calibrate.max_iterations", "the calibration did not "
                             f"converge in {self.max_iterations} virtual tests (the closest "
                             f"was test {worst['test']}, largest misfit "
                             f"{100 * max(map(abs, worst['misfit'].values())):.2f} %, "
                             f"tolerance {100 * self.tolerance:g} %)", "raise "
                             "calibrate.max_iterations or calibrate.tolerance; every test "
                             "tried is in the log")
        config = dict(self.config, material=material)
        res = respond(self.rect, config, tests=self.tests, steps_to_peak=self.steps_to_peak)
        if "f_st_Pa" in self.targets:
            disc = self.splitting(config, len(self.history) + 1)
            res["f_st_Pa"] = disc["f_st_Pa"]
            res["how"]["f_st_Pa"] = {"test": "splitting", "peak_reached": disc["complete"],
                                     "failure_mode": disc["failure_mode"],
                                     "quasi_static": disc["quasi_static"]}
            res["tests"]["splitting"] = disc
        misfit = {key: res[key] / target - 1.0 for key, target in self.targets.items()}
        entry = {"test": len(self.history) + 1,
                 "parameters": {name: material[name] for name in PARAMETER_BOUNDS},
                 "measured": {k: res[k] for k in TARGET_PARAMETER if k in res},
                 "misfit": misfit,
                 "peaks_reached": {k: res["how"][k]["peak_reached"] for k in _STRENGTHS
                                   if k in res}}
        self.history.append(entry)
        log.info(_line(entry["test"], material, entry["measured"], misfit))
        self._last = (dict(material), res)
        return res

    def converged(self, res) -> bool:
        return all(abs(res[k] / t - 1.0) <= self.tolerance for k, t in self.targets.items()) \
            and all(res["how"][k]["peak_reached"] for k in _STRENGTHS if k in self.targets)


def _tensile_key(targets):
    """The tensile strength among the targets (f_t or f_st), else None."""
    return next((k for k in _TENSILE if k in targets), None)


def _missed(res, targets, key, tolerance) -> bool:
    return abs(res[key] / targets[key] - 1.0) > tolerance


def _rescale(material, res, targets, parameters, source, tolerance) -> dict:
    """The updates: E_c to E's target, T and C together to a strength target (exact for the
    uniaxial tests, a step for the splitting test), each only while its target is missed.

    A met target is left alone: its update would move E_c or T by round-off (1e-4), and the
    compression peak is chaotic at that level (on the random packing of the recovery test,
    E_c 20.000 against 20.005 GPa moved f_c by 3 %), which would keep a search for C/T from
    ever seeing the same f_c twice.
    """
    out = dict(material)
    if "E_Pa" in targets and _missed(res, targets, "E_Pa", tolerance):
        out = _set(out, "matrix_E_GPa", out["matrix_E_GPa"] * targets["E_Pa"] / res["E_Pa"])
    key = _tensile_key(targets) or "f_c_Pa"
    if set(_PAIR) <= set(parameters) and _missed(res, targets, key, tolerance):
        factor = targets[key] / res[key]
        for name in _PAIR:
            out = _set(out, name, out[name] * factor)
    for name in parameters:
        lo, hi = PARAMETER_BOUNDS[name]
        if not lo < out[name] <= hi:
            key = next(k for k, p in TARGET_PARAMETER.items() if p == name)
            raise InputError(source, f"calibrate.targets.{TARGET_CONFIG[key][0]}",
                             f"out of reach: it needs material.{name} = {out[name]:.4g}, "
                             f"beyond its bounds ({lo:g}, {hi:g}]", "give a target the model "
                             "can reach")
    return out


def _solve(residual, x0, r0, x1, bounds, tolerance, unreachable, *, increasing=True,
           seen=None):
    """Root of ``residual`` from ``x0`` (residual ``r0``) and a first guess ``x1``.

    ``residual(x)`` runs a test; a residual within ``tolerance`` counts as zero, and the
    residual grows with x (``increasing``) or falls, as the model's physics says: so a
    positive residual sends the search down (up when falling).  Once two points bracket the
    root, :func:`scipy.optimize.brentq` finds it; without a sign change the search goes on to
    the bound the sign points to, and ``unreachable(values)`` (the residuals seen, by x) is
    raised when even the bound has the same sign.  The direction comes from the physics, not
    from the two points' values: near a flat stretch the noise of a test (a few per cent on a
    thousand particles) can make the nearer point the wrong one.  ``seen``, when given, is
    filled with the residuals by x (for :func:`_warn_if_unfelt`).
    """
    seen = {} if seen is None else seen
    seen[x0] = r0

    def banded(x):
        if x not in seen:
            seen[x] = residual(x)
        return 0.0 if abs(seen[x]) <= tolerance else seen[x]

    def sign(x):
        return math.copysign(1.0, seen[x])

    lo, hi = bounds
    if banded(x0) == 0.0:
        return x0
    down = (sign(x0) > 0) == increasing
    bound = lo if down else hi
    x1 = min(max(x1, lo), hi)
    if (x1 < x0) != down or x1 == x0:  # a guess against the physics: take the bound
        x1 = bound
    if x1 == x0:
        raise unreachable(seen)
    if banded(x1) == 0.0:
        return x1
    if sign(x1) != sign(x0):
        return brentq(banded, x0, x1, xtol=1e-6, rtol=1e-6)
    if x1 == bound:
        raise unreachable(seen)
    if banded(bound) == 0.0:
        return bound
    if sign(bound) == sign(x1):
        raise unreachable(seen)
    return brentq(banded, x1, bound, xtol=1e-6, rtol=1e-6)


def _warn_if_unfelt(seen, measured, parameter):
    """Warn when a search's points show ``measured`` barely moving with ``parameter``.

    ``seen`` holds relative misfits by the log of the parameter; between the two points
    farthest apart (at least 10 % apart), an elasticity ``d log(measured) / d log(parameter)``
    below :data:`UNFELT_ELASTICITY` means the target fixes the parameter only loosely: a
    test's scatter of a few per cent moves it by tens of per cent.
    """
    lo, hi = min(seen), max(seen)
    if hi - lo < math.log(1.1):
        return
    elasticity = (math.log1p(seen[hi]) - math.log1p(seen[lo])) / (hi - lo)
    if abs(elasticity) < UNFELT_ELASTICITY:
        log.warning("calibrate: %s barely feels %s here: it moved %+.2f %% while %s went "
                    "from %.4g to %.4g (elasticity %.3g), so the target fixes %s only loosely",
                    measured, parameter, 100 * ((1 + seen[hi]) / (1 + seen[lo]) - 1),
                    parameter, math.exp(lo), math.exp(hi), elasticity, parameter)


def _lattice_nu(a):
    return (1.0 - a) / (3.0 + a)


def calibrate(rect, config, targets: dict, *, parameters=None, tolerance=0.01,
              max_iterations=12, steps_to_peak=10000, source="config", splitting=None) -> dict:
    """Find the micro-parameters whose virtual tests meet ``targets``.

    Parameters
    ----------
    rect : Rectangle
        The specimen of the virtual tests (:mod:`ctdem.calibrate.rectangle`).
    config : dict
        Validated configuration: ``material`` holds the starting values, ``dem`` the
        numerics of the tests.
    targets : dict
        SI targets, any of ``E_Pa``, ``nu``, ``f_t_Pa``, ``f_c_Pa``, ``f_st_Pa``.
    parameters : list of str, optional
        The parameters to move (:func:`plan`).
    tolerance : float
        Largest relative misfit ``|measured / target - 1|`` accepted for every target.
    max_iterations : int
        Most virtual tests (parameter sets) tried.
    steps_to_peak : int
        Steps to each test's strain scale (:func:`ctdem.calibrate.response.respond`).
    source : str
        The configuration's name, for messages.
    splitting : callable, optional
        ``splitting(config, index) -> dict`` runs the splitting test at ``config``'s material
        (:func:`ctdem.calibrate.splitting.split`); required for an ``f_st_Pa`` target.

    Returns
    -------
    dict
        ``material`` (the ``material`` section at the values found, ITZ included),
        ``parameters``, ``response`` (:func:`~ctdem.calibrate.response.respond` at them),
        ``misfit``, ``history`` (every test: its parameters, measured values, misfit),
        ``tests_run``.

    Raises
    ------
    InputError
        A target out of reach, or no convergence in ``max_iterations`` tests (module
        docstring).
    """
    parameters = plan(targets, parameters, source)
    material = dict(config["material"])
    for name in parameters:
        if material[name] <= 0:
            raise InputError(source, f"material.{name}", "the start of a calibration must be "
                             "positive", f"give material.{name} > 0")
    trials = _Trials(rect, config, targets, tolerance, max_iterations, steps_to_peak, source,
                     splitting)
    state = {"material": material, "res": trials(material)}

    def run_at(material_at):
        res = trials(material_at)
        state["material"] = _rescale(material_at, res, targets, parameters, source, tolerance)
        state["res"] = res
        return res

    while not trials.converged(state["res"]):
        state["material"] = _rescale(state["material"], state["res"], targets, parameters,
                                     source, tolerance)
        if "nu" in targets:
            _search_nu(state, run_at, targets["nu"], tolerance, source)
        strengths = [k for k in _STRENGTHS if k in targets]
        if len(strengths) == 2:
            _search_ratio(state, run_at, targets, tolerance, source)
        elif strengths and not set(_PAIR) <= set(parameters):
            _search_single(state, run_at, strengths[0], targets[strengths[0]], tolerance,
                           source)
        state["res"] = trials(state["material"])
    res = state["res"]
    return {"material": state["material"], "parameters": parameters, "response": res,
            "misfit": {k: res[k] / t - 1.0 for k, t in targets.items()},
            "history": trials.history, "tests_run": trials.tests}


def _search_nu(state, run_at, nu_target, tolerance, source):
    """ks/kn for the nu target (nu depends on nothing else the calibration moves)."""
    a0 = state["material"]["nu"]
    r0 = state["res"]["nu"] / nu_target - 1.0
    base = _lattice_nu(a0)
    scale = state["res"]["nu"] / base if base > 0 else 1.0
    v = nu_target / scale  # the lattice's nu that corresponds to the target
    a1 = (1.0 - 3.0 * v) / (1.0 + v) if 0.0 < v < 1.0 / 3.0 else \
        (NU_C_BOUNDS[0] if v >= 1.0 / 3.0 else NU_C_BOUNDS[1])

    def residual(a):
        return run_at(_set(state["material"], "nu", a))["nu"] / nu_target - 1.0

    def unreachable(seen):
        nus = sorted(nu_target * (1.0 + r) for r in seen.values())
        return InputError(source, "calibrate.targets.nu", f"{nu_target:g} is out of reach: "
                          f"the specimen's nu went from {nus[0]:.4g} to {nus[-1]:.4g} over "
                          f"ks/kn {min(seen):.3g} to {max(seen):.3g} (searched "
                          f"{NU_C_BOUNDS[0]:g}-{NU_C_BOUNDS[1]:g}; a triangular lattice "
                          "reaches 0 to 1/3)", "give a nu target in that range")

    a = _solve(residual, a0, r0, a1, NU_C_BOUNDS, tolerance, unreachable,
               increasing=False)
    state["material"] = _set(state["material"], "nu", a)


def _search_ratio(state, run_at, targets, tolerance, source):
    """log(C/T) for the target f_c over the tensile strength (f_t or f_st); T and C scale
    together to the tensile target after every test."""
    tensile = _tensile_key(targets)
    name = TARGET_CONFIG[tensile][0].removesuffix("_MPa")
    wanted = targets["f_c_Pa"] / targets[tensile]
    m = state["material"]
    s0 = math.log(m["matrix_C_MPa"] / m["matrix_T_MPa"])
    ratio0 = state["res"]["f_c_Pa"] / state["res"][tensile]
    s1 = s0 + math.log(wanted / ratio0)

    def residual(s):
        m = state["material"]
        res = run_at(_set(m, "matrix_C_MPa", m["matrix_T_MPa"] * math.exp(s)))
        return res["f_c_Pa"] / res[tensile] / wanted - 1.0

    def unreachable(seen):
        ratios = sorted(wanted * (1.0 + r) for r in seen.values())
        return InputError(source, "calibrate.targets", f"f_c/{name} = {wanted:.4g} is out of "
                          f"reach: the specimen's f_c/{name} went from {ratios[0]:.4g} to "
                          f"{ratios[-1]:.4g} over C/T {math.exp(min(seen)):.3g} to "
                          f"{math.exp(max(seen)):.3g} (searched {CT_RATIO_BOUNDS[0]:g}-"
                          f"{CT_RATIO_BOUNDS[1]:g})", f"give {name}_MPa and f_c_MPa whose "
                          "ratio lies in that range")

    bounds = tuple(math.log(b) for b in CT_RATIO_BOUNDS)
    seen = {}
    try:
        s = _solve(residual, s0, ratio0 / wanted - 1.0, s1, bounds, tolerance, unreachable,
                   seen=seen)
    finally:
        _warn_if_unfelt(seen, f"f_c/{name}", "C/T")
    m = state["material"]
    state["material"] = _set(m, "matrix_C_MPa", m["matrix_T_MPa"] * math.exp(s))


def _exp_within(s, name):
    """``exp(s)`` kept within the schema's upper bound of ``name``: ``exp(log(b))`` can come
    out one ulp above ``b``, and a search that evaluates its bound must not be refused there."""
    return min(math.exp(s), PARAMETER_BOUNDS[name][1])


def _search_single(state, run_at, key, target, tolerance, source):
    """log of T (or C) alone for its strength target, the other held."""
    name = TARGET_PARAMETER[key]
    s0 = math.log(state["material"][name])
    r0 = state["res"][key] / target - 1.0
    s1 = s0 - math.log1p(r0)

    def residual(s):
        return run_at(_set(state["material"], name, _exp_within(s, name)))[key] / target - 1.0

    def unreachable(seen):
        values = sorted(target * (1.0 + r) / 1e6 for r in seen.values())
        return InputError(source, f"calibrate.targets.{TARGET_CONFIG[key][0]}",
                          f"{target / 1e6:g} MPa is out of reach with material.{name} "
                          f"alone: the specimen gave {values[0]:.4g} to {values[-1]:.4g} MPa",
                          f"list both matrix_T_MPa and matrix_C_MPa in calibrate.parameters")

    bounds = (math.log(1e-3 * PARAMETER_BOUNDS[name][1]), math.log(PARAMETER_BOUNDS[name][1]))
    seen = {}
    try:
        s = _solve(residual, s0, r0, s1, bounds, tolerance, unreachable, seen=seen)
    finally:
        _warn_if_unfelt(seen, TARGET_CONFIG[key][0].removesuffix("_MPa"), f"material.{name}")
    state["material"] = _set(state["material"], name, _exp_within(s, name))
