"""The DEM solver of ctdem: YADE's cohesive-frictional sphere model in 2D, in Numba.

:func:`run` (the stage's entry point, ``ctdem simulate``) runs a Brazilian test on a
specimen file; the modules are ``scene`` (arrays of a specimen), ``contacts`` (bonds,
neighbour list), the law and integration kernels, ``timestep``, ``loading``, ``energy``,
``guard`` (checks around a run) and ``driver`` (the run loop).
"""

import os as _os
from pathlib import Path

# Numba's OpenMP (libgomp) threads wait for the next parallel loop of a step.  Spinning
# without bound (libgomp's default, ~3 ms) steals the cores other jobs need on a shared
# machine: a step of a small scene took milliseconds.  Sleeping at once (passive, no spin)
# costs a futex wake-up of a halted virtual CPU per loop, about 0.2 ms on this VM, two per
# step: 30 % of a step of a 28k-particle disc.  So: passive, after a short spin of 10,000
# iterations (libgomp estimates 100,000 per ms): on an idle machine the partner thread is
# still spinning when the next loop starts.  Set before the OpenMP runtime starts (before
# the first parallel kernel runs); values set by the user win.  BENCHMARKS.md ## solver.
_os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
_os.environ.setdefault("GOMP_SPINCOUNT", "10000")

from ctdem.dem._kernel_cache import drop_stale as _drop_stale  # noqa: E402

# the step kernel compiles the law and integration kernels of other files into itself;
# Numba's cache does not see their edits (ctdem.dem._kernel_cache)
_drop_stale()

import numba  # noqa: E402

from ctdem.dem.convergence import convergence_attrs, convergence_check  # noqa: E402
from ctdem.dem.driver import checkpoint_path, run_scene  # noqa: E402
from ctdem.dem.presets import refused_kind  # noqa: E402
from ctdem.dem.scene import load_specimen  # noqa: E402
from ctdem.errors import InputError  # noqa: E402
from ctdem.formats.hdf5 import read_attrs  # noqa: E402
from ctdem.formats.outputs import claim_outputs  # noqa: E402

__all__ = ["run"]


def run(specimen, sim, config, *, resume=False, threads=None, progress=None,
        foreign_checkpoint="refuse") -> dict:
    """``ctdem simulate``: run the Brazilian test of a specimen file and write sim.h5.

    Parameters
    ----------
    specimen : path-like
        Specimen file (docs/file-formats.md).
    sim : path-like
        sim.h5 to write; the checkpoint ``<stem>.ckpt.h5`` goes beside it.
    config : dict
        The whole validated configuration (:func:`ctdem.config.load_config` or
        :func:`ctdem.config.validate_config`); ``material`` and ``dem`` are used,
        ``dem.preset`` and ``dem.guard.convergence_check`` included.
    resume : bool
        Continue from the checkpoint beside ``sim`` if present; a finished run changes
        nothing.
    threads : int, optional
        Numba threads (default: as set).
    progress : bool, optional
        Progress bar on stderr (default: when stderr is a terminal).
    foreign_checkpoint : {"refuse", "set_aside"}
        What ``resume`` does with a checkpoint of other parameters or another specimen
        (:func:`ctdem.dem.driver.run_scene`).

    Returns
    -------
    dict
        ``output``, ``steps``, ``p_max``, ``reason``, ``wall_s`` (and ``convergence`` when
        the convergence check ran).

    Raises
    ------
    InputError
        A bad thread count, specimen or parameter, or a run that became unstable.
    """
    if threads is not None:
        if threads < 1 or threads > numba.config.NUMBA_NUM_THREADS:
            raise InputError(None, "--threads", f"{threads} threads asked, "
                             f"{numba.config.NUMBA_NUM_THREADS} available",
                             f"give 1..{numba.config.NUMBA_NUM_THREADS}")
        numba.set_num_threads(int(threads))
    outputs = {"-o": sim, "checkpoint": checkpoint_path(sim)}
    if config["dem"].get("guard", {}).get("convergence_check"):
        outputs["convergence"] = Path(sim).with_name(Path(sim).stem + ".convergence.json")
    claim_outputs([specimen], outputs)
    refused_kind(config, read_attrs(specimen).get("mesostructure"))
    scene = load_specimen(specimen, config["material"])
    convergence = None
    if config["dem"].get("guard", {}).get("convergence_check"):
        def convergence(first):  # the rerun at half the rate, before sim.h5 is written
            first["convergence"] = convergence_check(scene, config, first, sim,
                                                     inputs=[specimen])
            return convergence_attrs(first["convergence"])
    return run_scene(scene, config, sim, resume=resume, inputs=[specimen], progress=progress,
                     foreign_checkpoint=foreign_checkpoint, more_attrs=convergence)
