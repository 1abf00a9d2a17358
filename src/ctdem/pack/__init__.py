"""Stage 2, pack: a phase map (or a random grading) becomes an assembly of spheres.

From a phase map (``phases.h5``): every aggregate label becomes one rigid cluster of
spheres of one diameter filling the grain (:mod:`ctdem.pack.clusters`); matrix spheres of the
configured grading fill the matrix pixels by an advancing front (:mod:`ctdem.pack.front`),
packed against the clusters; macro-voids and the outside stay empty
(:mod:`ctdem.pack.phasemap`).

Random mesostructure (paper Sect. 8, :mod:`ctdem.pack.random`): spheres of the random
grading fill a disc (or a rectangle); those of ``aggregate_min_diameter_mm`` and more are
aggregates (phase 2, free spheres whose contacts with the matrix are ITZ), the rest matrix.

Graded resolution (``pack.graded``): the grading's fine part only in a vertical band along
the loading axis, where the crack runs, the coarse part elsewhere
(:func:`ctdem.pack.graded.graded_pack`).

The stage's entry point is :func:`run` (what both the CLI verb ``ctdem pack`` and the
Snakemake rule call): it packs, reports the packing's quality (:mod:`ctdem.pack.quality`),
writes ``assembly.h5`` (:mod:`ctdem.formats.assembly`), the report (JSON) and the figures
(:mod:`ctdem.pack.figures`).
"""

from __future__ import annotations

import json
import logging
import time
from pathlib import Path

import numpy as np

from ctdem.codes import PHASE_MATRIX
from ctdem.errors import InputError
from ctdem.formats import hdf5
from ctdem.formats.assembly import write_assembly
from ctdem.formats.outputs import claim_outputs
from ctdem.formats.phases import read_phases
from ctdem.pack.footprint import check_phase_map, check_random
from ctdem.pack.grading import parse_grading
from ctdem.pack.phasemap import pack_phase_map, pixel_domain
from ctdem.pack.quality import (
    add_graded_report,
    outline_deviation,
    packing_report,
    warn_grading_error,
)
from ctdem.pack.random import pack_random, random_domain

__all__ = ["run"]


log = logging.getLogger(__name__)


def run(phases, assembly, config, *, report=None, figure_dir=None, seed=None,
        diameter_m=None, source="config"):
    """Stage 2: pack a phase map, or a random mesostructure, and write ``assembly.h5``.

    One entry point for both kinds of input: a phase map when ``phases`` is given, the
    random mesostructure of ``pack.random`` in a disc (or rectangle) of ``diameter_m``
    when ``phases`` is None.

    Parameters
    ----------
    phases : path-like or None
        ``phases.h5`` (:func:`ctdem.formats.phases.read_phases`); None for the random
        mesostructure.
    assembly : path-like
        ``assembly.h5`` to write.
    config : dict
        The validated configuration: its ``pack`` section, and for a phase map
        ``specimen.center_mm`` when present (the centre of the graded band).
    report : path-like, optional
        The packing report as JSON (:func:`ctdem.pack.quality.packing_report`).
    figure_dir : path-like, optional
        Folder for ``assembly.png`` and ``grading.png``.
    seed : int, optional
        Overrides ``pack.seed``.
    diameter_m : float, optional
        The random mesostructure's disc diameter (or rectangle width), m; required when
        ``phases`` is None.
    source : str
        The configuration's name in the random mesostructure's messages.

    Returns
    -------
    asm : Assembly
    report : dict

    Raises
    ------
    InputError
        For an unreadable phase map, a bad grading, or a non-positive diameter.
    """
    figures = None if figure_dir is None else Path(figure_dir)
    claim_outputs([phases], {"-o": assembly, "--report": report,
                             "assembly figure": figures and figures / "assembly.png",
                             "grading figure": figures and figures / "grading.png"},
                  folders={"--figures": figures} if figures else None)
    if phases is None:
        if diameter_m is None:
            raise InputError(None, "--diameter-mm", "missing with --random",
                             "give the disc diameter in mm")
        return _run_random(diameter_m, assembly, config, seed, report, figure_dir, source)
    return _run_phase_map(phases, assembly, config, report, figure_dir, seed)


def _write_report(path, report):
    if path is None:
        return
    with hdf5.atomic_path(path) as tmp:
        tmp.write_text(json.dumps(report, indent=2, sort_keys=True))


def _run_phase_map(phases_path, out_path, config, report_path, figure_dir, seed):
    """``ctdem pack PHASES.h5``: read, pack, check, write assembly (+ report, figures)."""
    phase, label, pixel_size = read_phases(phases_path)
    pack_cfg = config["pack"]
    check_phase_map(phase, pixel_size, pack_cfg, phases_path)
    disc_center = config.get("specimen", {}).get("center_mm")
    band_x = None if disc_center is None else 1e-3 * float(disc_center[0])
    start = time.perf_counter()
    asm = pack_phase_map(phase, label, pixel_size, pack_cfg, seed=seed, source=str(phases_path),
                         band_center_x=band_x)
    wall = time.perf_counter() - start
    grading = parse_grading(pack_cfg["matrix_grading"], phases_path, "pack.matrix_grading")
    matrix_area = float(np.count_nonzero(phase == PHASE_MATRIX)) * pixel_size**2
    report = packing_report(asm, grading, pixel_domain(phase == PHASE_MATRIX, pixel_size),
                            matrix_area)
    report["wall_s"] = wall
    report["outline_deviation_max_m"] = outline_deviation(asm, phase, label, pixel_size)
    add_graded_report(report, asm, grading, phases_path)
    warn_grading_error(report, phases_path)
    log.info("packed %d spheres (%d clusters) in %.1f s; coordination %.2f; filled %.3f",
             asm.n, report["clusters"], wall, report["coordination"],
             report["filled_fraction"])
    write_assembly(out_path, asm, inputs=[phases_path], parameters={"pack": pack_cfg})
    _write_report(report_path, report)
    if figure_dir is not None:
        from ctdem.pack import figures
        figures.assembly_figure(asm, f"{figure_dir}/assembly.png", phase=phase,
                                pixel_size=pixel_size)
        figures.grading_figure(report, f"{figure_dir}/grading.png")
    return asm, report


def _run_random(diameter, out_path, config, seed, report_path, figure_dir, source):
    """``ctdem pack --random``: pack a random mesostructure and write the assembly."""
    if not np.isfinite(diameter) or diameter <= 0:
        raise InputError(None, "--diameter-mm", f"must be positive, got {diameter * 1e3:g}",
                         "give the disc diameter in mm")
    pack_cfg = config["pack"]
    check_random(diameter, pack_cfg, source)
    start = time.perf_counter()
    asm = pack_random(diameter, pack_cfg, seed=seed, source=source)
    wall = time.perf_counter() - start
    rcfg = pack_cfg["random"]
    grading = parse_grading(rcfg["grading"], source, "pack.random.grading")
    if rcfg["shape"] == "rectangle":
        area = diameter * 1e-3 * rcfg["height_mm"]
    else:
        area = np.pi * diameter**2 / 4
    report = packing_report(asm, grading, random_domain(diameter, 1e-3 * rcfg["height_mm"]
                                                        if rcfg["shape"] == "rectangle"
                                                        else None), area)
    report["wall_s"] = wall
    add_graded_report(report, asm, grading, source, 1e-3 * rcfg["aggregate_min_diameter_mm"])
    warn_grading_error(report, source)
    log.info("random mesostructure D = %.0f mm: %d spheres in %.1f s; coordination %.2f",
             diameter * 1e3, asm.n, wall, report["coordination"])
    write_assembly(out_path, asm, parameters={"pack": pack_cfg, "diameter_m": diameter,
                                              "seed": seed})
    _write_report(report_path, report)
    if figure_dir is not None:
        from ctdem.pack import figures
        figures.assembly_figure(asm, f"{figure_dir}/assembly.png")
        figures.grading_figure(report, f"{figure_dir}/grading.png")
    return asm, report
