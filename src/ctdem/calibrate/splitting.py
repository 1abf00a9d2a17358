"""The Brazilian splitting test of a calibration: the study's own disc, run as the study runs it.

A splitting-strength target (``calibrate.targets.f_st_MPa``) is met on a disc of diameter
``calibrate.disc_diameter_mm`` (null: the smallest of ``specimen.diameters_mm``), cut as
``ctdem cut`` cuts it (the study's ``specimen`` section: loading bodies, gauge, cleaning) from
the assembly, or from a disc of ``pack.random``'s mesostructure (seed ``pack.seed``), and
simulated under the study's ``dem`` section: f_st = 2 P_max / (pi D L) is then the strength
the study's own runs would measure.  :func:`splitting_disc` makes the disc once;
:func:`split` runs it at one set of micro-parameters and analyses it (failure mode,
quasi-static verdict, whether the run passed its peak).

Unlike the uniaxial tests of :mod:`ctdem.calibrate.response`, this test is not similar to
itself under a change of ``T`` and ``C``: its loading rate is the study's, not scaled with the
strain to the peak.  The search rescales ``T`` and ``C`` by target / measured until the
misfit is within the tolerance, which takes a few more tests than the exact updates of the
uniaxial strengths.
"""

from __future__ import annotations

import copy
import dataclasses
import logging
from pathlib import Path

from ctdem.errors import InputError

__all__ = ["SplittingDisc", "splitting_disc", "split", "disc_diameter_m"]

log = logging.getLogger(__name__)


@dataclasses.dataclass(frozen=True)
class SplittingDisc:
    """The disc of a splitting target: its specimen file (in the calibration's work folder),
    diameter (m) and what it was made from."""

    specimen: Path
    diameter_m: float
    source: str


def disc_diameter_m(config) -> float:
    """``calibrate.disc_diameter_mm``, or the smallest of ``specimen.diameters_mm`` (m)."""
    given = config["calibrate"]["disc_diameter_mm"]
    return 1e-3 * float(given if given is not None else min(config["specimen"]["diameters_mm"]))


def splitting_disc(config, assembly, workdir, *, seed=None, source_name="config"):
    """Cut (or pack and cut) the disc of the splitting test into ``workdir``.

    Parameters
    ----------
    config : dict
        Validated configuration (``calibrate``, ``specimen``, ``pack`` for the random source).
    assembly : path-like or None
        ``assembly.h5`` for ``calibrate.source: assembly``.
    workdir : path-like
        A folder of the calibration's own (removed after it).
    seed : int, optional
        Overrides ``pack.seed`` for the random source.
    source_name : str
        The configuration's name, for messages.

    Returns
    -------
    SplittingDisc

    Raises
    ------
    InputError
        The lattice source (it has no disc), or a disc that does not fit the assembly.
    """
    from ctdem import pack, specimen

    kind = config["calibrate"]["source"]
    if kind == "lattice":
        raise InputError(source_name, "calibrate.targets.f_st_MPa", "the lattice source has no "
                         "disc to split", "give the assembly (calibrate.source: assembly) or "
                         "--random")
    diameter_m = disc_diameter_m(config)
    workdir = Path(workdir)
    made_of = str(assembly)
    if kind == "random":
        assembly = workdir / "splitting_assembly.h5"
        disc_config = copy.deepcopy(config)
        disc_config["pack"]["random"]["shape"] = "disc"
        pack.run(None, assembly, disc_config, seed=seed, diameter_m=diameter_m,
                 source=source_name)
        made_of = "the random mesostructure"
    path = workdir / "splitting_specimen.h5"
    specimen.run(assembly, path, config, diameter_m=diameter_m, seed=seed)
    return SplittingDisc(path, diameter_m, f"D = {1e3 * diameter_m:g} mm disc of {made_of}")


def split(disc: SplittingDisc, config, index: int) -> dict:
    """Run the splitting test of ``disc`` with ``config["material"]``; its strength and validity.

    Parameters
    ----------
    disc : SplittingDisc
    config : dict
        Validated configuration at the micro-parameters tried (``material``, ``dem``,
        ``analysis``).
    index : int
        The test's number in the calibration (names its files in the work folder).

    Returns
    -------
    dict
        ``f_st_Pa``, ``P_max_N``, ``diameter_m``, ``thickness_m``, ``particles``,
        ``complete`` (the run passed its peak and stopped by its criterion),
        ``failure_mode``, ``quasi_static``, ``steps``, ``wall_s``.
    """
    import ctdem.analysis
    import ctdem.dem

    sim = disc.specimen.with_name(f"splitting_{index:03d}.h5")
    ctdem.dem.run(disc.specimen, sim, config, progress=False)
    metrics = ctdem.analysis.run(sim, sim.with_suffix(".json"), config)
    return {"f_st_Pa": 1e6 * metrics["sigma_max_MPa"], "P_max_N": metrics["P_max_N"],
            "diameter_m": disc.diameter_m, "thickness_m": 1e-3 * metrics["thickness_mm"],
            "particles": metrics["particles"], "complete": bool(metrics["complete"]),
            "failure_mode": metrics["failure_mode"],
            "quasi_static": metrics["quasi_static"], "steps": metrics["steps"],
            "wall_s": metrics["wall_s"]}
