"""The ``ctdem`` command line: one verb per pipeline stage.

Each verb is registered by a small ``_add_<verb>`` function below that declares
its arguments and the function it runs.  Stage code is imported lazily, so
``ctdem --help`` stays fast.  Bad input (:class:`ctdem.errors.InputError`) is
printed as one line on stderr and exits with code 2.
"""

from __future__ import annotations

import argparse
import logging
import sys

from ctdem import __version__
from ctdem.errors import InputError

__all__ = ["main", "build_parser"]


def _add_config_option(parser):
    parser.add_argument("--config", metavar="FILE", default=None,
                        help="YAML configuration (defaults for every missing key)")


VERBS = []  # the _add_<verb> functions, in the order the pipeline runs them


def verb(function):
    """Register an ``_add_<verb>(subparsers)`` function."""
    VERBS.append(function)
    return function


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every registered verb."""
    parser = argparse.ArgumentParser(
        prog="ctdem",
        description="From a micro-CT slice of concrete to a DEM size-effect report.")
    parser.add_argument("--version", action="version", version=f"ctdem {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log debug messages")
    subparsers = parser.add_subparsers(dest="verb", metavar="VERB", required=True)
    for add in VERBS:
        add(subparsers)
    return parser


def main(argv=None) -> int:
    """Run ``ctdem`` with ``argv``; return the exit code."""
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.INFO,
                        format="%(levelname)s %(name)s: %(message)s", stream=sys.stderr)
    try:
        args.run(args)
    except InputError as error:
        print(f"ctdem {args.verb}: error: {error}", file=sys.stderr)
        return 2
    return 0


# --- verbs ------------------------------------------------------------------------------
# Each stage adds its own block here: a decorated _add_<verb> and the _run_<verb> it calls.


@verb
def _add_segment(subparsers):
    parser = subparsers.add_parser(
        "segment", help="CT slice -> phase map: IMAGE -> phases.h5 (+ overlay, CSVs)",
        description="Denoise, correct the brightness bias, classify void / matrix / aggregate, "
                    "split touching grains and drop grains and voids below their minimum size. "
                    "Writes PHASES.h5 and, unless given elsewhere, segment/overlay.png, "
                    "segment/phase_fractions.csv and segment/aggregates.csv beside it.")
    parser.add_argument("image", metavar="IMAGE",
                        help="TIFF, PNG or PGM (8/16-bit or float; a 3-D stack with --slice)")
    parser.add_argument("--pixel-size-mm", type=float, default=None, metavar="P",
                        help="pixel size in mm (default: from the file's metadata)")
    parser.add_argument("--pixel-size-assumed", action="store_true",
                        help="record that the pixel size is an assumption, not a measurement")
    parser.add_argument("--slice", type=int, default=None, metavar="K",
                        help="slice index of a 3-D stack (axis 0)")
    parser.add_argument("--slices", default=None, metavar="START:STOP[:STEP]",
                        help="segment these slices of a 3-D stack, Python slice semantics "
                             "(stop exclusive), each to -o DIR/phases_z<slice>.h5 with its "
                             "side outputs in DIR/segment_z<slice>/ (ctdem.segment.stack)")
    parser.add_argument("--strokes-slice", type=int, default=None, metavar="K",
                        help="the stack's slice the --strokes are drawn on (default: the "
                             "slice segmented, the first of --slices; segment.strokes_slice)")
    _add_config_option(parser)
    parser.add_argument("-o", "--output", metavar="PHASES.h5 | DIR", required=True,
                        help="the phase map; with --slices, the folder of the phase maps")
    parser.add_argument("--overlay", metavar="PNG", default=None,
                        help="overlay figure (default: <output folder>/segment/overlay.png)")
    parser.add_argument("--fractions", metavar="CSV", default=None,
                        help="phase fractions (default: <output folder>/segment/phase_fractions.csv)")
    parser.add_argument("--aggregates", metavar="CSV", default=None,
                        help="aggregate sizes and shapes (default: <output folder>/segment/aggregates.csv)")
    parser.add_argument("--labels", metavar="FILE", default=None,
                        help="a label image made elsewhere (integer TIFF/PNG of the slice's "
                             "size) instead of ctdem's classification; sets segment.labels")
    parser.add_argument("--label-map", metavar="MAP", default=None,
                        help="its values' phases, e.g. 0:outside,1:void,2:matrix,3:aggregate "
                             "(segment.label_map)")
    parser.add_argument("--method", choices=("threshold", "trained"), default=None,
                        help="segment.method: grey-level thresholds, or a random forest "
                             "trained from --strokes (or a saved --model)")
    parser.add_argument("--strokes", metavar="FILE", default=None,
                        help="sparse strokes image for --method trained, 0 = not drawn "
                             "(segment.strokes)")
    parser.add_argument("--stroke-map", metavar="MAP", default=None,
                        help="the strokes' values' phases (segment.stroke_map, default "
                             "1:void,2:matrix,3:aggregate,4:outside)")
    parser.add_argument("--model", metavar="FILE", default=None,
                        help="a model saved by an earlier --method trained run, for another "
                             "slice of the same scan (segment.model)")
    parser.add_argument("--model-output", metavar="FILE", default=None,
                        help="where a model trained from strokes is saved (default: <output "
                             "folder>/segment/model.joblib)")
    parser.add_argument("--phases", choices=("void_matrix_aggregate", "void_matrix"),
                        default=None, help="segment.phases: void_matrix gives voids and matrix "
                                           "only (a mortar model)")
    parser.set_defaults(run=_run_segment)


_SEGMENT_OPTIONS = ("labels", "label_map", "method", "strokes", "stroke_map", "strokes_slice",
                    "model", "phases")
"""The ``ctdem segment`` options that set a ``segment`` key of the same name."""


def _run_segment(args):
    from ctdem import segment
    from ctdem.config import load_config

    given = {key: getattr(args, key) for key in _SEGMENT_OPTIONS if getattr(args, key) is not None}
    config = load_config(args.config, {"segment": given} if given else None)
    if args.slices is not None:
        from ctdem.segment.stack import run_stack

        for option in ("slice", "overlay", "fractions", "aggregates"):
            if getattr(args, option) is not None:
                raise InputError(args.image, f"--{option}", "given with --slices",
                                 f"leave --{option} out: each slice's files go into -o DIR")
        run_stack(args.image, args.output, config, args.slices,
                  pixel_size_mm=args.pixel_size_mm, model_output=args.model_output,
                  pixel_size_is_assumption=args.pixel_size_assumed)
        return
    segment.run(args.image, args.output, config,
                pixel_size_mm=args.pixel_size_mm, slice_index=args.slice, overlay=args.overlay,
                fractions=args.fractions, aggregates=args.aggregates,
                model_output=args.model_output,
                pixel_size_is_assumption=args.pixel_size_assumed)


@verb
def _add_phantom(subparsers):
    parser = subparsers.add_parser(
        "phantom", help="synthetic CT slice with known truth (for testing segment)",
        description="Irregular aggregates 2-14 mm, sand grains < 2 mm and micro-pores < 1 mm "
                    "(truth: matrix), macro-voids, blur, brightness bias, rings and noise. "
                    "Writes IMAGE (pixel size in its TIFF resolution tags) and TRUTH.h5.")
    parser.add_argument("-o", "--output", metavar="IMAGE", required=True,
                        help=".tif (uint8/uint16/float32), .png or .pgm (uint8/uint16)")
    parser.add_argument("--truth", metavar="TRUTH.h5", required=True)
    parser.add_argument("--pixel-size-mm", type=float, default=0.1, metavar="P")
    parser.add_argument("--size-mm", type=float, nargs=2, default=(60.0, 60.0),
                        metavar=("HEIGHT", "WIDTH"))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--dtype", choices=("uint8", "uint16", "float32"), default="uint16")
    parser.add_argument("--disc", action="store_true",
                        help="a cylinder's slice: a disc of material with air around it")
    parser.add_argument("--noise", type=float, default=0.035, help="noise sigma (matrix = 0.5)")
    parser.add_argument("--bias", type=float, default=0.12, help="brightness bias amplitude")
    parser.add_argument("--bias-kind", choices=("radial", "planar"), default="radial")
    parser.add_argument("--rings", type=float, default=0.03, help="ring artefact amplitude")
    parser.add_argument("--blur-px", type=float, default=0.8, help="point-spread sigma (px)")
    parser.add_argument("--aggregates", choices=("bright", "textured"), default="bright",
                        help="textured: aggregates of the paste's mean grey level, told apart "
                             "by a fine texture and dark rims (ctdem.segment.phantom)")
    parser.add_argument("--strokes", metavar="PNG", default=None,
                        help="also write strokes drawn from the truth (1 void, 2 matrix, "
                             "3 aggregate, 4 outside, 0 not drawn) for segment --method trained")
    parser.set_defaults(run=_run_phantom)


def _run_phantom(args):
    from ctdem.formats.outputs import claim_outputs
    from ctdem.segment.phantom import make_phantom, write_phantom

    claim_outputs([], {"-o": args.output, "--truth": args.truth, "--strokes": args.strokes})
    phantom = make_phantom(size_mm=tuple(args.size_mm), pixel_size_mm=args.pixel_size_mm,
                           seed=args.seed, disc=args.disc, noise=args.noise, bias=args.bias,
                           bias_kind=args.bias_kind, rings=args.rings, blur_px=args.blur_px,
                           aggregates=args.aggregates)
    write_phantom(phantom, args.output, args.truth, dtype=args.dtype)
    if args.strokes:
        from ctdem.segment.phantom_strokes import write_strokes

        write_strokes(phantom.phase, args.strokes, seed=args.seed)


@verb
def _add_pack(subparsers):
    parser = subparsers.add_parser(
        "pack", help="phase map (or a random grading) -> assembly of spheres",
        description="Pack rigid aggregate clusters and matrix spheres into a phase map, or "
                    "(--random) a random 3-phase mesostructure into a disc.")
    parser.add_argument("phases", nargs="?", metavar="PHASES.h5", help="phase map (segment)")
    parser.add_argument("--random", action="store_true", help="random mesostructure")
    parser.add_argument("--diameter-mm", type=float, default=None,
                        help="disc diameter (or rectangle width) of the random mesostructure")
    parser.add_argument("--seed", type=int, default=None, help="overrides pack.seed")
    parser.add_argument("-o", "--output", required=True, metavar="ASSEMBLY.h5")
    parser.add_argument("--report", metavar="FILE.json", default=None,
                        help="write the packing report (quality figures) as JSON")
    parser.add_argument("--figures", metavar="DIR", default=None,
                        help="write assembly.png and grading.png into DIR")
    _add_config_option(parser)
    parser.set_defaults(run=_run_pack)


def _run_pack(args):
    from ctdem import pack
    from ctdem.config import load_config

    config = load_config(args.config)
    if args.random:
        if args.phases is not None:
            raise InputError(args.phases, None, "a phase map was given with --random",
                             "give either PHASES.h5 or --random --diameter-mm D")
        if args.diameter_mm is None:
            raise InputError(None, "--diameter-mm", "missing with --random",
                             "give the disc diameter in mm")
        pack.run(None, args.output, config, report=args.report, figure_dir=args.figures,
                 seed=args.seed, diameter_m=args.diameter_mm * 1e-3,
                 source=args.config or "config")
    else:
        if args.phases is None:
            raise InputError(None, "PHASES.h5", "missing", "give a phase map, or --random")
        pack.run(args.phases, args.output, config, report=args.report,
                 figure_dir=args.figures, seed=args.seed)


@verb
def _add_cut(subparsers):
    parser = subparsers.add_parser(
        "cut", help="assembly -> disc specimen with loading bodies and CMOD gauge",
        description="Cut a disc through the clusters of an assembly and add the loading "
                    "bodies (rod or plates) and the CMOD gauge.")
    parser.add_argument("assembly", metavar="ASSEMBLY.h5")
    parser.add_argument("--diameter-mm", type=float, required=True)
    parser.add_argument("--center-mm", type=float, nargs=2, metavar=("X", "Y"), default=None,
                        help="disc centre in the assembly (default: specimen.center_mm, or "
                             "the field's centre)")
    parser.add_argument("--center-index", type=int, default=None, metavar="K",
                        help="disc centre K of specimen.replicate_centers_mm (a list, or auto: "
                             "refused, naming how many fit and where, when K is beyond them)")
    parser.add_argument("--angle-deg", type=float, default=0.0, metavar="A",
                        help="loading axis, counter-clockwise from the slice's vertical: the "
                             "disc is cut at the same place and turned so that this diameter "
                             "is loaded (default 0)")
    parser.add_argument("-o", "--output", required=True, metavar="SPECIMEN.h5")
    parser.add_argument("--figure", metavar="FILE.png", default=None)
    _add_config_option(parser)
    parser.set_defaults(run=_run_cut)


def _run_cut(args):
    from ctdem import specimen
    from ctdem.config import load_config

    center = None if args.center_mm is None else (args.center_mm[0] * 1e-3,
                                                  args.center_mm[1] * 1e-3)
    if center is not None and args.center_index is not None:
        raise InputError(None, "--center-index", "given with --center-mm",
                         "give one of --center-mm and --center-index")
    specimen.run(args.assembly, args.output, load_config(args.config),
                 diameter_m=args.diameter_mm * 1e-3, center=center, angle_deg=args.angle_deg,
                 center_index=args.center_index, figure=args.figure)


@verb
def _add_import(subparsers):
    parser = subparsers.add_parser(
        "import", help="packing CSV (x_m, y_m, r_m[, phase, cluster]) -> specimen",
        description="Build a specimen file from a packing made elsewhere (YADE, LIGGGHTS, by "
                    "hand); rows marked load_top/load_bottom are the loading bodies.")
    parser.add_argument("csv", metavar="PACKING.csv")
    parser.add_argument("-o", "--output", required=True, metavar="SPECIMEN.h5")
    parser.add_argument("--loading", default=None, metavar="KIND",
                        help="loading bodies to generate when the CSV has none, one of "
                             "ctdem.specimen.loading.LOADING_BODIES (rod, plates, jaws, strips; default "
                             "specimen.loading)")
    parser.add_argument("--figure", metavar="FILE.png", default=None)
    parser.add_argument("--allow-implausible", action="store_true",
                        help="import a disc wider than 1 m, a sphere larger than D/4 or spheres "
                             "off the main body as they are (refused by default)")
    _add_config_option(parser)
    parser.set_defaults(run=_run_import)


def _run_import(args):
    from ctdem import specimen
    from ctdem.config import load_config

    specimen.run_import(args.csv, args.output, load_config(args.config), loading=args.loading,
                        figure=args.figure, allow_implausible=args.allow_implausible)


@verb
def _add_calibrate(subparsers):
    parser = subparsers.add_parser(
        "calibrate", help="micro-parameters from macroscopic targets: ASSEMBLY.h5 -> "
                          "calibration.yaml",
        description="Virtual uniaxial tension and compression tests of a rectangle of the "
                    "meso-structure (cut from ASSEMBLY.h5, or --random, or --lattice); moves "
                    "material.matrix_E_GPa, nu, matrix_T_MPa and matrix_C_MPa (the ITZ at its "
                    "ratios) from the config's values until E, nu, f_t and f_c (and the splitting "
                    "strength f_st of the study's own disc) meet the targets, one log line per "
                    "test. Writes CALIBRATION.yaml: a material "
                    "section a study takes with --configfile / --config, and the record.")
    parser.add_argument("assembly", nargs="?", metavar="ASSEMBLY.h5",
                        help="assembly of ctdem pack (calibrate.source: assembly)")
    source = parser.add_mutually_exclusive_group()
    source.add_argument("--random", action="store_true",
                        help="pack the rectangle with pack.random (calibrate.source: random)")
    source.add_argument("--lattice", action="store_true",
                        help="a regular triangular lattice (calibrate.source: lattice)")
    for option, key, unit in (("--E-GPa", "E_GPa", "GPa"), ("--nu", "nu", ""),
                              ("--f-t-MPa", "f_t_MPa", "MPa"), ("--f-c-MPa", "f_c_MPa", "MPa"),
                              ("--f-st-MPa", "f_st_MPa", "MPa")):
        parser.add_argument(option, dest=key, type=float, default=None, metavar=unit or "NU",
                            help=f"target (calibrate.targets.{key})")
    parser.add_argument("--parameters", default=None, metavar="NAMES",
                        help="comma-separated material keys to move (calibrate.parameters), "
                             "e.g. matrix_E_GPa,matrix_T_MPa")
    parser.add_argument("--seed", type=int, default=None, help="overrides pack.seed (--random)")
    parser.add_argument("-o", "--output", required=True, metavar="CALIBRATION.yaml")
    _add_config_option(parser)
    parser.set_defaults(run=_run_calibrate)


def _run_calibrate(args):
    from ctdem import calibrate
    from ctdem.config import load_config

    given = {}
    if args.random or args.lattice:
        if args.assembly is not None:
            raise InputError(args.assembly, "ASSEMBLY.h5", "given with --random or --lattice",
                             "give one source")
        given["source"] = "random" if args.random else "lattice"
    elif args.assembly is not None:
        given["source"] = "assembly"
    targets = {key: getattr(args, key) for key in ("E_GPa", "nu", "f_t_MPa", "f_c_MPa",
                                                   "f_st_MPa")
               if getattr(args, key) is not None}
    if targets:
        given["targets"] = targets
    if args.parameters is not None:
        given["parameters"] = [name.strip() for name in args.parameters.split(",")]
    config = load_config(args.config, {"calibrate": given} if given else None)
    calibrate.run(args.assembly, args.output, config, seed=args.seed,
                  source_name=args.config or "config")


@verb
def _add_simulate(subparsers):
    parser = subparsers.add_parser(
        "simulate", help="specimen -> DEM Brazilian test (sim.h5)",
        description="Bond the specimen, run the DEM Brazilian splitting test with the material "
                    "and dem config sections, and write time series, energies, bonds and "
                    "snapshots to SIM.h5. A checkpoint SIM.ckpt.h5 is kept beside it.")
    parser.add_argument("specimen", metavar="SPECIMEN.h5")
    parser.add_argument("-o", "--output", required=True, metavar="SIM.h5")
    parser.add_argument("--resume", action="store_true",
                        help="continue from SIM.ckpt.h5 if it exists (bit-identical)")
    parser.add_argument("--threads", type=int, default=None, metavar="N",
                        help="Numba threads (default: all cores)")
    parser.add_argument("--preset", default=None, metavar="NAME",
                        help="numerical preset fast, balanced or accurate (measured in "
                             "benchmarks/trade; sets dem.preset, its keys replace the config's)")
    parser.add_argument("--convergence-check", action="store_true",
                        help="also rerun at half the loading rate and write the change in "
                             "sigma_max to SIM.convergence.json (doubles the cost)")
    _add_config_option(parser)
    parser.set_defaults(run=_run_simulate)


def _run_simulate(args):
    from ctdem.config import load_config
    from ctdem.dem import run

    dem = {}
    if args.preset is not None:
        dem["preset"] = args.preset
    if args.convergence_check:
        dem["guard"] = {"convergence_check": True}
    config = load_config(args.config, {"dem": dem} if dem else None)
    run(args.specimen, args.output, config, resume=args.resume, threads=args.threads)


@verb
def _add_analyze(subparsers):
    parser = subparsers.add_parser(
        "analyze", help="metrics of one simulation: sim.h5 -> metrics.json (+ CSV row)",
        description="Strength, brittleness angle, FPZ width, energy, bonds and contacts of "
                    "one Brazilian test. Writes METRICS.json and a one-row CSV beside it.")
    parser.add_argument("sim", metavar="SIM.h5", help="simulation file (ctdem simulate)")
    _add_config_option(parser)
    parser.add_argument("-o", "--output", metavar="METRICS.json", required=True)
    parser.set_defaults(run=_run_analyze)


def _run_analyze(args):
    import ctdem.analysis
    from ctdem.config import load_config

    ctdem.analysis.run(args.sim, args.output, load_config(args.config))


@verb
def _add_export(subparsers):
    parser = subparsers.add_parser(
        "export", help="VTK files for ParaView: sim.h5 -> DIR/ (.vtu per state, .pvd series)",
        description="Write every snapshot of SIM.h5 (pre80, peak, post80, end) as VTK XML "
                    "files: particles, bonds, the crack (broken bonds) and the force chains "
                    "(strong compressive contacts), one .vtu per set and state and one .pvd "
                    "time series per set, plus export.json. DIR is replaced whole.")
    parser.add_argument("sim", metavar="SIM.h5", help="simulation file (ctdem simulate)")
    parser.add_argument("-o", "--output", metavar="DIR", required=True,
                        help="output folder: new, empty, or an earlier export")
    parser.add_argument("--force-chain-fraction", type=float, default=None, metavar="F",
                        help="a force chain is a contact above F times the largest compressive "
                             "force (default: analysis.strong_force_fraction, 0.5)")
    _add_config_option(parser)
    parser.set_defaults(run=_run_export)


def _run_export(args):
    import ctdem.export
    from ctdem.config import load_config

    ctdem.export.run(args.sim, args.output, load_config(args.config),
                     force_chain_fraction=args.force_chain_fraction)


@verb
def _add_report(subparsers):
    parser = subparsers.add_parser(
        "report", help="size-effect report: metrics.json... -> report.pdf, tables/, figures/",
        description="The size-effect table and fit, the paper's figures for every diameter "
                    "and a summary of the inputs, as report.pdf, tables/*.csv, figures/*.png.")
    parser.add_argument("metrics", metavar="METRICS.json", nargs="+",
                        help="one per specimen (ctdem analyze)")
    _add_config_option(parser)
    parser.add_argument("--sims", metavar="SIM.h5", nargs="+", default=None,
                        help="simulation files in the order of METRICS (default: the sim_file "
                             "each metrics.json names)")
    parser.add_argument("--figure", metavar="PNG", action="append", default=[],
                        help="an earlier stage's figure to include (repeatable)")
    parser.add_argument("--table", metavar="CSV", action="append", default=[],
                        help="a small CSV summarised on the inputs page, e.g. phase fractions "
                             "(repeatable)")
    parser.add_argument("-o", "--output", metavar="DIR", required=True,
                        help="folder for report.pdf, tables/ and figures/")
    parser.set_defaults(run=_run_report)


def _run_report(args):
    import ctdem.report
    from ctdem.config import load_config

    ctdem.report.run(args.metrics, args.output, load_config(args.config), sims=args.sims,
                     extra_figures=args.figure, input_tables=args.table)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
