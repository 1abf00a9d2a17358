"""The driver: the run loop of a Brazilian test, from a scene to sim.h5.

``run_scene`` makes the bonds, picks the time step, then advances the step kernel
from event to event: a time-series row every ``output_every_steps``, a progress line
every ``progress_every_steps`` (and a bar with an ETA on a terminal), a checkpoint
every ``checkpoint_every_steps`` and on every stop.  The neighbour list is rebuilt
when a particle has moved half the skin; the critical step is re-estimated then
(an automatic dt follows it, growing at most 5 % per estimate; a fixed dt above it
stops the run).  The run stops when P stays below ``stop_fraction`` P_max after the
peak, at a CMOD or displacement limit, or at ``max_steps``; it stops with a
checkpoint and a one-line error on non-finite values or a growing energy residual.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import sys
import time
from pathlib import Path

import numba
import numpy as np

from ctdem.analysis.completeness import (
    STOP_CLIMB_BACK,
    STOP_CMOD_CAP,
    STOP_CRACK_OPEN_PREFIX,
    STOP_CRITERION_PREFIX,
)
from ctdem.codes import KIND_TOP
from ctdem.dem import bearing, guard, loading
from ctdem.dem.checkpoint import read_checkpoint, read_checkpoint_extra, set_aside, write_checkpoint
from ctdem.dem.controls import CONTROLS
from ctdem.dem.diagnosis import residual_advice
from ctdem.dem.energy import TERMS
from ctdem.dem.layout import (
    PRM_BAND_HALF,
    PRM_DAMPING,
    PRM_FIRST_ORDER,
    PRM_PARALLEL,
    PRM_YADE_COMPAT,
    SC_DT,
)
from ctdem.dem.presets import apply_preset
from ctdem.dem.record import Recorder
from ctdem.dem.state import SimState
from ctdem.dem.timestep import check_dt, critical_dt
from ctdem.errors import InputError
from ctdem.formats import sim as sim_format
from ctdem.formats.hdf5 import file_sha256

__all__ = ["prepare", "run_scene", "checkpoint_path", "stop_reason", "STOP_HOLD_ROWS"]

log = logging.getLogger(__name__)

#: rows that P must stay below stop_fraction P_max (a loader that lost contact for a
#: moment, as in YADE's rod-loaded discs, must not end the test)
STOP_HOLD_ROWS = 20


def checkpoint_path(output) -> Path:
    """The checkpoint file of an output: ``sim.h5`` -> ``sim.ckpt.h5``."""
    output = Path(output)
    return output.with_name(output.stem + ".ckpt.h5")


def _scale_masses(scene, factor):
    """The scene with every mass and inertia times ``factor`` (density scaling, >= 1)."""
    factor = float(factor)
    if factor == 1.0:
        return scene
    if not factor >= 1.0:
        raise InputError(None, "dem.mass_scaling", f"{factor} is below 1", "use a factor >= 1")
    log.info("mass scaling: every mass and inertia x %g (critical step x %.4g)", factor,
             math.sqrt(factor))
    return dataclasses.replace(scene, m=scene.m * factor, inertia=scene.inertia * factor,
                               cl_m=scene.cl_m * factor, cl_inertia=scene.cl_inertia * factor)


def prepare(scene, config):
    """The state of a run before its first step: bonds, neighbour list, loading and dt.

    Parameters
    ----------
    scene : Scene
    config : dict
        The validated configuration, its preset applied (``material`` and ``dem``).

    Returns
    -------
    SimState
        Masses scaled by ``dem.mass_scaling``, the law and loading parameters set, the
        bonds of the bearing zones strengthened (``material.bearing_zone_mm``,
        :mod:`ctdem.dem.bearing`), and dt ``dem.dt_s`` or ``dem.dt_safety`` times the
        critical step.

    Raises
    ------
    InputError
        No loading bodies, no CMOD gauge under CMOD control, bearing zones not below the
        disc's radius, a fixed dt above the critical one, or no contact at all.
    """
    dem, material = config["dem"], config["material"]
    scene = _scale_masses(scene, dem.get("mass_scaling", 1.0))
    spec_r = scene.r[scene.kind < KIND_TOP]
    skin = dem["skin_factor"] * float(np.mean(spec_r))
    tolerance = material["bond_tolerance"]
    if tolerance is None:
        tolerance = scene.bond_factor_hint
    state = SimState(scene, bond_tolerance=tolerance, skin=skin)
    prm = state.prm
    prm[PRM_DAMPING] = dem["damping"]
    prm[PRM_BAND_HALF] = 0.5e-3 * dem["band_width_mm"]
    prm[PRM_YADE_COMPAT] = float(dem["yade_compat"])
    prm[PRM_FIRST_ORDER] = float(dem["cluster_damping"] == "first_order")
    parallel = scene.n >= dem["parallel_min_particles"] and numba.get_num_threads() > 1
    prm[PRM_PARALLEL] = float(parallel)
    loading.configure(state, dem)
    state.bearing_zone_bonds = bearing.strengthen(state, material)
    crit = critical_dt(scene, state.inter, state.p["x"], state.p["y"],
                       include_kr=dem["dt_include_kr"])
    if dem["dt_s"] is not None:
        check_dt(dem["dt_s"], crit)
        dt = dem["dt_s"]
    else:
        if not math.isfinite(crit):
            raise InputError(scene.source, "particles", "no contact or bond in the scene",
                             "check the specimen (or set dem.dt_s)")
        dt = dem["dt_safety"] * crit
    state.sc[SC_DT] = dt
    log.info("scene: %d particles (%d clusters), %d bonds, dt %.4g s (critical %.4g s), "
             "%s kernels, %d threads", scene.n, scene.n_clusters, state.bonds["i"].size, dt,
             crit, "parallel (while faster than serial)" if parallel else "serial",
             numba.get_num_threads())
    return state


def _reestimate(state, dem, where):
    crit = critical_dt(state.scene, state.inter, state.p["x"], state.p["y"],
                       cl_x=state.c["cx"], cl_y=state.c["cy"], include_kr=dem["dt_include_kr"])
    dt = state.dt
    if dem["dt_s"] is not None:
        if dt > crit:
            return (f"time step {dt:.4g} s became unstable (critical {crit:.4g} s) at step "
                    f"{state.step}")
        return None
    new = min(dem["dt_safety"] * crit, 1.05 * dt)
    state.sc[SC_DT] = new
    return None


class _Progress:
    def __init__(self, dem, enabled):
        self.dem = dem
        self.enabled = enabled
        self.t0 = time.monotonic()

    def fraction(self, state, rec, row):
        dem = self.dem
        parts = [state.step / dem["max_steps"]]
        if dem["max_displacement_mm"]:
            parts.append(row["v_top"] / (1e-3 * dem["max_displacement_mm"]))
        if dem["max_cmod_mm"]:
            parts.append(row["cmod"] / (1e-3 * dem["max_cmod_mm"]))
        if rec.p_max > 0 and row["P"] < rec.p_max and dem["stop_fraction"] < 1:
            parts.append(0.5 + 0.5 * (1 - row["P"] / rec.p_max) / (1 - dem["stop_fraction"]))
        return min(max(parts), 1.0)

    def bar(self, state, rec, row, wall):
        if not self.enabled:
            return
        frac = self.fraction(state, rec, row)
        eta = wall * (1 - frac) / frac if frac > 0 else float("nan")
        filled = int(30 * frac)
        sys.stderr.write(f"\r[{'#' * filled}{'.' * (30 - filled)}] {100 * frac:5.1f}% "
                         f"step {state.step} P {row['P']:.4g} N ETA {eta:6.0f} s ")
        sys.stderr.flush()


def _check(state, rec, row, dem):
    """A reason to stop with an error, or None (no energy check when residual_limit is null)."""
    e = row["energy"]
    if not (np.all(np.isfinite(state.sc)) and math.isfinite(float(np.sum(state.p["x"])))):
        return f"non-finite values at step {state.step}"
    w = e["W"]
    limit = dem["residual_limit"]
    if limit is None:
        return None
    if rec.p_max > 0 and w > 1e-9 and abs(e["residual"]) > limit * w:
        return (f"energy residual {e['residual']:.3g} J is {abs(e['residual']) / w:.1%} of W at "
                f"step {state.step}")
    return None


def _open_through(per_mille):
    """The stop reason of a crack open through: CMOD grown by ``per_mille`` of D."""
    return f"{STOP_CRACK_OPEN_PREFIX} {per_mille:g} per mille of D after the peak"


def stop_reason(state, rec, row, dem):
    """The reason to end the test cleanly after an output row, or None to go on.

    The test ends at ``dem.max_steps``, at ``dem.max_displacement_mm`` of the top body or
    ``dem.max_cmod_mm`` of CMOD, or past the peak (bonds broke and P is below P_max): when
    the crack is open through, CMOD grown by at least ``dem.stop_cmod_over_d`` D since the
    peak once P has also fallen below 0.8 P_max after it (the ``post80`` snapshot exists) or
    is back at :data:`ctdem.analysis.completeness.STOP_CLIMB_BACK` P_max (the halves bear
    on the loaders again; going on, their load could pass the split's peak), or by
    :data:`ctdem.analysis.completeness.STOP_CMOD_CAP` times that growth in any case (a disc
    whose halves bear on wide loaders again after the split would otherwise be squeezed on
    and on), or once the crack opened (CMOD at least twice its value at the peak, or the top
    moved on by its displacement at the peak) and P stayed below
    ``dem.stop_fraction`` of P_max for :data:`STOP_HOLD_ROWS` rows in a row.

    Parameters
    ----------
    state : SimState
        The run's state (``step``; ``scene.cmod_left``: whether there is a gauge).
    rec : Recorder
        The rows so far (``p_max``, ``peak_cmod``, ``peak_v``, the snapshots ``snaps``) and
        the count ``below`` of consecutive rows below the fraction, which this call updates.
    row : dict
        The output row just recorded (``v_top``, ``cmod`` in m, ``P`` in N,
        ``broken_bonds``).
    dem : dict
        The validated ``dem`` config section.

    Returns
    -------
    str or None
        The reason (``"max_steps"``, ``"displacement limit"``, ``"CMOD limit"``,
        ``"CMOD past ... per mille of D after the peak"``, the same followed by ``", P back
        at 0.95 P_max"``, or ``"P below ... P_max after the peak"``), or None.
    """
    if state.step >= dem["max_steps"]:
        return "max_steps"
    if dem["max_displacement_mm"] and row["v_top"] >= 1e-3 * dem["max_displacement_mm"]:
        return "displacement limit"
    if dem["max_cmod_mm"] and row["cmod"] >= 1e-3 * dem["max_cmod_mm"]:
        return "CMOD limit"
    # past the peak means the crack opened: CMOD at least twice its peak value, or the top
    # moved on by its peak displacement (a disc that split away from the gauge, or has none);
    # a loader that crushed the sphere under it and lost contact for a while (YADE's
    # rod-loaded discs) does not end the test
    opened = row["v_top"] >= 2.0 * rec.peak_v
    if state.scene.cmod_left.size:
        opened |= row["cmod"] >= 2.0 * rec.peak_cmod and row["cmod"] - rec.peak_cmod > 1e-6
    past_peak = rec.p_max > 0 and row["broken_bonds"] > 0 and row["P"] < rec.p_max
    if past_peak and dem["stop_cmod_over_d"] and state.scene.cmod_left.size:
        over_d = (row["cmod"] - rec.peak_cmod) / state.scene.diameter_m
        if over_d >= dem["stop_cmod_over_d"]:
            per_mille = 1e3 * dem["stop_cmod_over_d"]
            if "post80" in rec.snaps:
                return _open_through(per_mille)
            if row["P"] >= STOP_CLIMB_BACK * rec.p_max:
                return _open_through(per_mille) + f", P back at {STOP_CLIMB_BACK:g} P_max"
            if over_d >= dem["stop_cmod_over_d"] * STOP_CMOD_CAP:
                return _open_through(per_mille * STOP_CMOD_CAP)
    if past_peak and opened and row["P"] < dem["stop_fraction"] * rec.p_max:
        rec.below += 1
        if rec.below >= STOP_HOLD_ROWS:
            return f"{STOP_CRITERION_PREFIX} {dem['stop_fraction']:.2f} P_max after the peak"
    else:
        rec.below = 0
    return None


def run_scene(scene, config, output, *, resume=False, inputs=(), progress=None,
              stop_at_step=None, prepared=None, more_attrs=None,
              foreign_checkpoint="refuse") -> dict:
    """Run the Brazilian test of ``scene`` and write ``output`` (sim.h5).

    Parameters
    ----------
    scene : Scene
    config : dict
        The validated configuration (``material`` and ``dem`` sections are used).
    output : path-like
        sim.h5 to write; the checkpoint goes beside it (:func:`checkpoint_path`).
    resume : bool
        Continue from the checkpoint if there is one.  A checkpoint of a finished run
        changes nothing: sim.h5 is left as it is (written again from the checkpoint only
        when it is missing).
    inputs : sequence of path-like
        Input files for the provenance.
    progress : bool, optional
        Progress bar on stderr (default: when stderr is a terminal).
    stop_at_step : int, optional
        Write a checkpoint and return at this step without writing ``output`` (tests).
    prepared : callable, optional
        ``prepared(state, config)``, called on the state :func:`prepare` made (its config,
        the preset applied) before the rate guard and the first step, to change it in place
        (the YADE cross-check's bonding step).
    more_attrs : callable, optional
        ``more_attrs(result) -> dict``: root attributes of sim.h5 computed once the run has
        ended, before sim.h5 is written (the convergence study); should it raise, sim.h5 is
        written without them and the error passes on.

    foreign_checkpoint : {"refuse", "set_aside"}
        A checkpoint made with other parameters or another specimen: refused (an error, the
        default of ``ctdem simulate --resume``), or renamed ``*.set-aside-<time>.h5`` with a
        warning and the run started afresh (the workflow: a changed setting reruns cleanly).

    Returns
    -------
    dict
        ``output``, ``steps``, ``p_max``, ``reason``, ``wall_s`` (and ``unchanged``: True
        when a finished run was resumed and nothing was done).

    Raises
    ------
    InputError
        Bad parameters, a time step above the critical one, or a run that became unstable
        (after writing a checkpoint).
    """
    config = apply_preset(config)
    output = Path(output)
    params = {"material": config["material"], "dem": config["dem"]}
    state, config, guard_info = _prepare_run(scene, config, prepared)
    run = _Run(state, config["dem"], params, checkpoint_path(output), inputs)
    finished = _resume(run, foreign_checkpoint) if resume else None
    if finished and _ends_here(run, finished):
        return _already_finished(run, output, config, finished, guard_info, more_attrs)
    bar = _Progress(run.dem, sys.stderr.isatty() if progress is None else progress)
    run.t0 = time.monotonic()
    try:
        reason = _loop(run, bar, stop_at_step)
    except KeyboardInterrupt:
        run.save()
        raise
    if reason is None:
        return {"output": None, "steps": state.step, "p_max": run.rec.p_max,
                "reason": "stop_at_step", "wall_s": time.monotonic() - run.t0}
    if bar.enabled:
        sys.stderr.write("\n")
    return _finish(run, output, config, reason, guard_info, more_attrs)


class _Run:
    """A run in progress: its state, recorder, checkpoint and wall clock."""

    def __init__(self, state, dem, params, ckpt, inputs):
        self.state = state
        self.dem = dem
        self.params = params
        self.ckpt = ckpt
        self.inputs = inputs
        self.specimen_sha256 = [file_sha256(p) for p in inputs]
        self.rec = Recorder()
        self.wall_before = 0.0  # wall time of the runs before a resume
        self.t0 = time.monotonic()
        self.saved_at = self.t0

    def wall(self) -> float:
        return self.wall_before + time.monotonic() - self.t0

    def due(self) -> bool:
        """Whether ``dem.checkpoint_every_s`` of wall time passed since the last save."""
        return time.monotonic() - self.saved_at >= self.dem["checkpoint_every_s"]

    def identity(self) -> dict:
        """What a checkpoint must match to be continued: parameters and specimen."""
        return {"parameters": _canon(self.params), "n": self.state.scene.n,
                "specimen_sha256": self.specimen_sha256}

    def save(self, stop_reason=None):
        extra = dict(self.identity(), wall_s=self.wall(), stop_reason=stop_reason)
        write_checkpoint(self.ckpt, self.state, self.rec, extra, self.inputs, self.params)
        self.saved_at = time.monotonic()


def _prepare_run(scene, config, prepared):
    """Guard checks, the prepared state, the hook, the rate guard: (state, config, info)."""
    guard_info = guard.before_run(scene, config)  # size, memory, inertial number
    state = prepare(scene, config)
    if prepared is not None:
        prepared(state, config)
    config = guard.apply_rate_guard(state, config, guard_info)
    return state, config, guard_info


def _resume(run, foreign="refuse"):
    """Continue from the checkpoint if there is one; return its stop reason if it finished.

    A checkpoint whose parameters or specimen differ is refused or set aside
    (``foreign``, :func:`run_scene`) before anything of it is loaded.
    """
    ckpt = run.ckpt
    if not ckpt.is_file():
        log.info("no checkpoint %s: starting from step 0", ckpt)
        return None
    extra = read_checkpoint_extra(ckpt)
    if {k: extra.get(k) for k in run.identity()} != run.identity():
        if foreign == "set_aside":
            aside = set_aside(ckpt)
            log.warning("%s was made with other parameters or another specimen: set aside "
                        "as %s; starting from step 0", ckpt, aside.name)
            return None
        raise InputError(ckpt, "parameters", "checkpoint made with other parameters or "
                         "another specimen", "delete it or run without --resume")
    read_checkpoint(ckpt, run.state, run.rec)
    run.wall_before = extra["wall_s"]
    log.info("resumed from %s at step %d", ckpt, run.state.step)
    return extra.get("stop_reason")


def _ends_here(run, reason) -> bool:
    """Whether the stop rule of this code also ends, at its last row, the run that a
    finished checkpoint stopped by ``reason``.

    A rule of an older ctdem may have stopped sooner; the run then goes on from there, as
    a run of this code from step 0 would have (the state and the recorder, its count of
    rows below the fraction too, are the checkpoint's).
    """
    rec = run.rec
    row = {name: rec.rows[name][-1] for name in ("v_top", "cmod", "P", "broken_bonds")}
    if stop_reason(run.state, rec, row, run.dem) is not None:
        return True
    log.info("%s: stopped by \"%s\" at step %d, where this code's stop rule goes on: "
             "continuing", run.ckpt, reason, run.state.step)
    return False


def _already_finished(run, output, config, reason, guard_info, more_attrs):
    """A resumed run that had finished: nothing to do, or sim.h5 rewritten if it is gone."""
    state, rec = run.state, run.rec
    if output.is_file():
        log.info("%s: the run is complete (%s at step %d); nothing to do", output, reason,
                 state.step)
        return {"output": output, "steps": state.step, "p_max": rec.p_max, "reason": reason,
                "wall_s": run.wall_before, "unchanged": True}
    log.info("%s: the run is complete (%s at step %d); writing sim.h5 from the checkpoint",
             output, reason, state.step)
    run.t0 = time.monotonic()
    return _finish(run, output, config, reason, guard_info, more_attrs, save=False)


def _loop(run, bar, stop_at_step):
    """Advance from event to event until a stop reason (None: stopped at ``stop_at_step``).

    Events: a row every ``output_every_steps`` (checked, then the stop rule), a progress
    line every ``progress_every_steps``, a checkpoint every ``checkpoint_every_steps`` or
    ``checkpoint_every_s`` of wall time, whichever comes first (a kill loses minutes).
    """
    state, rec, dem, ckpt = run.state, run.rec, run.dem, run.ckpt
    if state.step == 0 and not rec.rows["step"]:
        rec.record(state)
    reason = None
    every = {"out": dem["output_every_steps"], "prog": dem["progress_every_steps"],
             "ckpt": dem["checkpoint_every_steps"]}
    while reason is None:
        step = state.step
        target = min((step // e + 1) * e for e in every.values())
        target = min(target, dem["max_steps"])
        if stop_at_step is not None:
            target = min(target, stop_at_step)
        _, rebuilt = state.advance(target - step)
        if rebuilt:
            problem = _reestimate(state, dem, "dem.dt_s")
            if problem:
                run.save()
                raise InputError(None, "dem.dt_s", problem + f"; checkpoint {ckpt}",
                                 "lower dem.dt_s (or leave it null)")
        step = state.step
        if step % every["out"] == 0 or step >= dem["max_steps"]:
            row = rec.record(state)
            problem = _check(state, rec, row, dem)
            if problem:
                run.save()
                raise InputError(None, "dem", problem + f"; checkpoint {ckpt}",
                                 residual_advice(rec.energy["whole"], rec.rows["broken_bonds"],
                                                 rate_key=CONTROLS[dem["control"]].rate_key,
                                                 P=rec.rows["P"]))
            reason = stop_reason(state, rec, row, dem)
            wall = run.wall()
            bar.bar(state, rec, row, wall)
            if step % every["prog"] == 0 or reason:
                _log_row(state, row, wall)
        if reason is None and (step % every["ckpt"] == 0 or run.due()):
            run.save()
        if stop_at_step is not None and step >= stop_at_step and reason is None:
            run.save()
            return None
    return reason


def _log_row(state, row, wall):
    e = row["energy"]
    res = e["residual"] / e["W"] if e["W"] > 0 else 0.0
    log.info("step %d t %.5g s v %.5g mm P %.5g N CMOD %.5g mm broken %d "
             "dt %.4g residual %.3g%% wall %.0f s", state.step, state.t,
             1e3 * row["v_top"], row["P"], 1e3 * row["cmod"],
             row["broken_bonds"], state.dt, 100 * res, wall)


def _finish(run, output, config, reason, guard_info, more_attrs, save=True):
    """The last checkpoint (it remembers the stop reason), the guard's attributes and the
    one write of sim.h5."""
    state, rec = run.state, run.rec
    if save:
        run.save(stop_reason=reason)
    wall = run.wall()
    log.info("stopped at step %d: %s; P_max %.5g N; wall %.1f s", state.step, reason,
             rec.p_max, wall)
    sim = _sim(output, state, rec, config, wall, reason)
    sim.attrs.update(guard.annotate(sim.series, sim.energy, guard_info, state.scene, config))
    result = {"output": output, "steps": state.step, "p_max": rec.p_max, "reason": reason,
              "wall_s": wall}
    try:
        if more_attrs is not None:
            sim.attrs.update(more_attrs(result))
    finally:  # sim.h5 is written once, whatever more_attrs did
        sim_format.write_sim(output, sim, inputs=run.inputs, parameters=run.params)
    return result


def _canon(params):
    import json

    return json.dumps(params, sort_keys=True)


def _sim(output, state, rec, config, wall, reason):
    """The run as a :class:`~ctdem.formats.sim.Sim`, in memory (the guard's attrs to come)."""
    scene = state.scene
    series = {f.name: np.asarray(rec.rows[f.name]) for f in sim_format.SERIES}
    broken = {f.name: np.asarray(rec.rows[f.name]) for f in sim_format.BROKEN}
    energy = {region: {term: np.asarray(rec.energy[region][term]) for term in TERMS}
              for region in ("whole", "band", "rest")}
    particles = {"x0": scene.x, "y0": scene.y, "r": scene.r, "phase": scene.phase,
                 "cluster": scene.cluster}
    snapshots = {name: sim_format.Snapshot(name, snap["attrs"], {k: v for k, v in snap.items()
                                                      if k != "attrs"})
                 for name, snap in rec.finish(state).items()}
    spec = int(np.count_nonzero(scene.kind < KIND_TOP))
    attrs = {
        "dt": state.dt, "particle_steps": spec * state.step, "wall_s": wall,
        "diameter_m": scene.diameter_m, "thickness_m": scene.thickness_m,
        "loading_kind": scene.loading_kind, "control": config["dem"]["control"],
        "stop_reason": reason or "", "p_max_N": rec.p_max,
        "yade_compat": config["dem"]["yade_compat"],
        "mass_scaling": float(config["dem"].get("mass_scaling", 1.0)),
        "bond_capacity": scene.materials.bond_capacity,
        "kinetic_energy": "on-step estimate m v(n-1/2).v(n+1/2)/2",
        **scene.made_by,  # what made the specimen: its replicate, angle, seed, centre
        **bearing.sim_attrs(scene, config["material"], state.bearing_zone_bonds),
    }
    return sim_format.Sim(Path(output), attrs, series, broken, energy["whole"], energy["band"],
               energy["rest"], 1e-3 * config["dem"]["band_width_mm"], dict(state.bonds),
               particles, snapshots)
