"""Stage 2, pack: a phase map (or a random grading) becomes an assembly of spheres.

From a phase map (``phases.h5``): every aggregate label becomes one rigid cluster of
spheres of one diameter filling the grain (:mod:`ctdem.pack.clusters`); matrix spheres of the
configured grading fill the matrix pixels by an advancing front (:mod:`ctdem.pack.front`),
packed against the clusters; macro-voids and the outside stay empty.

Random mesostructure (paper Sect. 8): spheres of the random grading fill a disc (or a
rectangle); those of ``aggregate_min_diameter_mm`` and more are aggregates (phase 2,
free spheres whose contacts with the matrix are ITZ), the rest matrix.

Graded resolution (``pack.graded``): the grading's fine part only in a vertical band along
the loading axis, where the crack runs, the coarse part elsewhere
(:func:`ctdem.pack.graded.graded_pack`).

The result is written as ``assembly.h5`` (docs/file-formats.md) with a report of the
packing's quality (:func:`packing_report`).
"""

from __future__ import annotations

import json
import logging
import time

import numpy as np

from ctdem.codes import PHASE_MATRIX
from ctdem.errors import InputError
from ctdem.formats import hdf5
from ctdem.formats.assembly import write_assembly
from ctdem.formats.phases import read_phases
from ctdem.pack.grading import parse_grading
from ctdem.pack.phasemap import pack_phase_map, pixel_domain
from ctdem.pack.quality import _add_graded_report, _check_report, outline_deviation, packing_report
from ctdem.pack.random import pack_random, random_domain

__all__ = ["run_pack", "run_pack_random"]


log = logging.getLogger(__name__)


def _write_report(path, report):
    if path is None:
        return
    with hdf5.atomic_path(path) as tmp:
        tmp.write_text(json.dumps(report, indent=2, sort_keys=True))


def run_pack(phases_path, out_path, config, report_path=None, figure_dir=None, seed=None):
    """``ctdem pack PHASES.h5``: read, pack, check, write assembly (+ report, figures)."""
    phase, label, pixel_size = read_phases(phases_path)
    pack_cfg = config["pack"]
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
    _add_graded_report(report, asm, grading, phases_path)
    _check_report(report, phases_path)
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


def run_pack_random(diameter, out_path, config, seed=None, report_path=None, figure_dir=None,
                    source="config"):
    """``ctdem pack --random``: pack a random mesostructure and write the assembly."""
    if not np.isfinite(diameter) or diameter <= 0:
        raise InputError(None, "--diameter-mm", f"must be positive, got {diameter * 1e3:g}",
                         "give the disc diameter in mm")
    pack_cfg = config["pack"]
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
    _add_graded_report(report, asm, grading, source, 1e-3 * rcfg["aggregate_min_diameter_mm"])
    _check_report(report, source)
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
