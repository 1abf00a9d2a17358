# Configuration checks and helpers shared by every rule file; no heavy imports here, since
# this runs while Snakemake parses the DAG. Bad input (the config, the samples sheet, the
# sweep) ends the workflow here, before any job, as a ctdem verb ends: one line, exit code 2.
import re
import sys

from snakemake.utils import Paramspace

import ctdem.config
import ctdem.costs
import ctdem.sweep
from ctdem.errors import InputError
from ctdem.formats.samples_sheet import check_per_image_keys, read_samples
from ctdem.formats.spares import read_spares
from ctdem.specimen.replicates import NAME_PATTERN, specimen_names
from ctdem.specimen.spares import find_specimen, spare_count

CONFIG_SOURCE = " + ".join(str(path) for path in workflow.configfiles) or "config"


def checked(load):
    """``load()``; its InputError ends the workflow with one line and exit code 2 (an error
    without a file names the configuration's files)."""
    try:
        return load()
    except InputError as error:
        if error.path is None:
            error = InputError(CONFIG_SOURCE, error.field, error.problem, error.fix)
        print(f"snakemake: error: {error}", file=sys.stderr)
        sys.exit(2)


config.update(checked(lambda: ctdem.config.validate_config(config, source=CONFIG_SOURCE)))
# every row of the samples sheet: results/<sample>/..., each with its own report
SAMPLES = checked(lambda: read_samples(config["samples"]))
checked(lambda: check_per_image_keys(SAMPLES, config["segment"], CONFIG_SOURCE))
# the sweep's points (presets x material sets), each simulated under results/<sample>/<point>/
# named by its values (Paramspace); none without a sweep: results/<sample>/<specimen>/
POINT_CONFIGS = checked(lambda: ctdem.sweep.check_sweep(config, len(SAMPLES), CONFIG_SOURCE))
checked(lambda: ctdem.sweep.check_sample_configs(config, SAMPLES, CONFIG_SOURCE))


def _sample_config(sample):
    """The configuration of ``sample``: the study's, with the sample's own file (the samples
    sheet's config column) merged over it."""
    own = SAMPLES[sample]["config"]
    return checked(lambda: ctdem.config.overlay_config(config, own)) if own else config


SAMPLE_CONFIG = {sample: _sample_config(sample) for sample in SAMPLES}
# each sample's specimens (sweep.diameters_mm x .replicates, else specimen's), cut once
SPECIMEN_CONFIG = {
    sample: ctdem.sweep.specimen_config(SAMPLE_CONFIG[sample]) for sample in SAMPLES
}
SPECIMENS = {
    sample: checked(lambda: specimen_names(SPECIMEN_CONFIG[sample])) for sample in SAMPLES
}
if POINT_CONFIGS:
    import pandas as pd  # only for a sweep: the default run's DAG is built without it

    POINTS = Paramspace(pd.DataFrame(ctdem.sweep.points(config)), filename_params="*",
                        single_wildcard="point")
else:
    POINTS = None
POINT_NAMES = list(POINTS.instance_patterns) if POINTS else []
POINT_CONFIG = dict(zip(POINT_NAMES, POINT_CONFIGS))
POINT_VALUES = dict(zip(POINT_NAMES, ctdem.sweep.points(config)))

RESULTS_DIR = config["results_dir"]
RESULTS = f"{RESULTS_DIR}/{{sample}}"
# every job's log and benchmark file beside the results it belongs to: two studies of the
# same sample in two results_dirs keep their own
LOGS = f"{RESULTS_DIR}/logs"


def _alternatives(names):
    """A wildcard constraint matching exactly ``names`` (nothing when there are none)."""
    return "|".join(re.escape(name) for name in names) or "(?!)"


wildcard_constraints:
    sample=_alternatives(SAMPLES),
    point=_alternatives(POINT_CONFIG),
    name=NAME_PATTERN,
    seed=r"\d+",
    round=r"[1-9]\d*",
    diameter=r"\d+(\.\d+)?",


# What a user asks for, by stage: the metrics (analyze.smk) and the reports (report.smk) add
# their outputs under their own key; Snakemake finds every file they are made from.
FINAL_TARGETS = {}


def final_targets():
    """Every target the stages registered, in stage order."""
    return [path for paths in FINAL_TARGETS.values() for path in paths]


def run_folder(sample, point=None):
    """The folder of the specimens' runs of ``sample``: results/<sample>/, or
    results/<sample>/<point>/ at a point of the sweep."""
    return "/".join([RESULTS_DIR, sample, *([point] if point else [])])


def run_dirs():
    """``(sample, point, folder)`` of every run: each sample at each point of the sweep
    (point None and the sample's own folder without one)."""
    return [(sample, point, run_folder(sample, point))
            for sample in SAMPLES for point in (POINT_NAMES or [None])]


def spares_of(sample, rounds):
    """The spares of ``sample`` that its first ``rounds`` rounds test (checkpoint spares:
    each round is planned once the tests before it are judged), in order."""
    names = []
    for number in range(1, rounds + 1):
        spares = read_spares(checkpoints.spares.get(sample=sample, round=number).output.spares)
        if not spares["spares"]:
            break
        names += spares["spares"]
    return names


def tested_specimens(sample, point=None):
    """Every specimen the run of ``sample`` (at ``point``) tests: its replicates, then the
    spares that stand in for those the size-effect fit leaves out (specimen.spares; none at
    a sweep's point, where every point tests the same specimens)."""
    rounds = 0 if point else spare_count(SPECIMEN_CONFIG[sample])
    if not rounds:
        return SPECIMENS[sample]
    diameters = SPECIMEN_CONFIG[sample]["specimen"]["diameters_mm"]
    return sorted(SPECIMENS[sample] + spares_of(sample, rounds),  # stable: spares after
                  key=lambda name: diameters.index(replicate_of_name(sample, name).diameter_mm))


def run_files(wildcards, filename):
    """``filename`` of every specimen the run ``wildcards`` names (sample, point) tests."""
    point = wildcards.get("point")
    folder = run_folder(wildcards.sample, point)
    return [f"{folder}/{name}/{filename}" for name in tested_specimens(wildcards.sample, point)]


def run_specimen_files(filename):
    """``filename`` of every replicate of every run, spares aside: ``(sample, point, path)``
    each (the targets known before any run)."""
    return [(sample, point, f"{folder}/{name}/{filename}")
            for sample, point, folder in run_dirs() for name in SPECIMENS[sample]]


def tested_files(filename):
    """``filename`` of every specimen every run tests, spares included:
    ``(sample, point, path)`` each."""
    return [(sample, point, f"{folder}/{name}/{filename}")
            for sample, point, folder in run_dirs()
            for name in tested_specimens(sample, point)]


def spare_files(filename):
    """``filename`` of every spare of every run (those :func:`run_specimen_files` leaves out)."""
    return [f"{folder}/{name}/{filename}" for sample, point, folder in run_dirs()
            for name in tested_specimens(sample, point) if name not in SPECIMENS[sample]]


def tested_before(wildcards):
    """The metrics of every specimen of the sample tested before round ``wildcards.round``:
    its replicates and the spares of the rounds before."""
    folder = run_folder(wildcards.sample)
    names = SPECIMENS[wildcards.sample] + spares_of(wildcards.sample, int(wildcards.round) - 1)
    return [f"{folder}/{name}/metrics.json" for name in names]


def run_origins():
    """What each run's metrics come from, by its folder: the sample's series, name and slice,
    and the sweep point's values (the columns of results/replicates.csv)."""
    return {
        folder: {"series": SAMPLES[sample]["series"], "sample": sample,
                 "slice": SAMPLES[sample]["slice"], **POINT_VALUES.get(point, {})}
        for sample, point, folder in run_dirs()
    }


def run_config(wildcards):
    """The configuration a job of the run ``wildcards`` names is made with: its point's
    (preset, material set), else its sample's."""
    point = wildcards.get("point")
    return POINT_CONFIG[point] if point else SAMPLE_CONFIG[wildcards.sample]


def sample_config(wildcards):
    """The configuration of the sample ``wildcards.sample`` (:func:`_sample_config`)."""
    return SAMPLE_CONFIG[wildcards.sample]


def sample_of(wildcards):
    """The description of the sample ``wildcards.sample`` (a row of the samples sheet)."""
    return SAMPLES[wildcards.sample]


def replicate_of_name(sample, name):
    """What makes the specimen ``name`` of ``sample`` (ctdem.specimen.replicates.Replicate):
    a replicate or a spare."""
    return find_specimen(SPECIMEN_CONFIG[sample], name)


def replicate_of(wildcards):
    """:func:`replicate_of_name` of the specimen ``wildcards`` names."""
    return replicate_of_name(wildcards.sample, wildcards.name)


def assembly_path(sample, name):
    """The assembly the specimen ``name`` of ``sample`` is cut from. Of a CT slice:
    assembly.h5 for pack.seed, assembly_s<seed>.h5 for another seed of
    specimen.replicate_seeds or a spare (made by the rule pack_seed); of a random mesostructure,
    assembly_D<D>_s<seed>.h5, a disc of the specimen's diameter (the rule pack_random)."""
    folder = run_folder(sample)
    if SAMPLES[sample]["random"]:
        return f"{folder}/assembly_{random_disc(sample, name)}.h5"
    own = SAMPLE_CONFIG[sample]["pack"]["seed"]
    seed = replicate_of_name(sample, name).seed
    if seed is None or seed == own:
        return f"{folder}/assembly.h5"
    return f"{folder}/assembly_s{seed}.h5"


def random_disc(sample, name):
    """``D<D>_s<seed>``: the random disc the specimen ``name`` of ``sample`` is cut from, its
    diameter and pack seed (rule pack_random's wildcards)."""
    rep = replicate_of_name(sample, name)
    seed = SAMPLE_CONFIG[sample]["pack"]["seed"] if rep.seed is None else rep.seed
    return f"D{rep.diameter_mm:g}_s{seed}"


def assembly_of(wildcards):
    """:func:`assembly_path` of the specimen ``wildcards`` names."""
    return assembly_path(wildcards.sample, wildcards.name)


def pack_figures_of(wildcards):
    """The packing figure and grading of the sample ``wildcards.sample``: its assembly's, or
    for a random mesostructure those of its first specimen's disc (rule pack_random)."""
    sample = wildcards.sample
    folder = f"{run_folder(sample)}/pack"
    if SAMPLES[sample]["random"]:
        folder = f"{folder}/{random_disc(sample, SPECIMENS[sample][0])}"
    return [f"{folder}/assembly.png", f"{folder}/grading.png"]


def diameter_mm(wildcards):
    """The disc diameter (mm) of the specimen ``wildcards.name``, from its name alone."""
    return replicate_of(wildcards).diameter_mm


def simulate_threads(wildcards):
    """Threads of the simulation of ``wildcards`` (ctdem.costs)."""
    return ctdem.costs.simulate_threads(diameter_mm(wildcards), run_config(wildcards),
                                        random=SAMPLES[wildcards.sample]["random"])


def simulate_mem_mb(wildcards):
    """Memory (MB) of the simulation of ``wildcards`` (ctdem.costs)."""
    return ctdem.costs.simulate_mem_mb(diameter_mm(wildcards), run_config(wildcards),
                                       random=SAMPLES[wildcards.sample]["random"])


def simulate_runtime_min(wildcards, attempt):
    """Runtime (minutes) of the simulation of ``wildcards``, times its attempt (ctdem.costs)."""
    return ctdem.costs.simulate_runtime_min(diameter_mm(wildcards), run_config(wildcards),
                                            attempt, random=SAMPLES[wildcards.sample]["random"])


def simulate_expected_runtime_s(wildcards):
    """Expected wall time (s) of the simulation of ``wildcards``: a dry run lists it beside
    the limit (ctdem.costs)."""
    return ctdem.costs.simulate_expected_runtime_s(diameter_mm(wildcards), run_config(wildcards),
                                                   random=SAMPLES[wildcards.sample]["random"])


def stage_runtime_min(stage):
    """The runtime (minutes) of a job of ``stage`` (ctdem.costs.STAGES), times its attempt."""
    return lambda wildcards, attempt: attempt * ctdem.costs.STAGES[stage].runtime_min


def segment_figures_of(wildcards):
    """The segmentation overlay and phase fractions of a CT sample (the report's inputs
    page); none for a random mesostructure, which has no image."""
    if SAMPLES[wildcards.sample]["random"]:
        return {}
    folder = f"{run_folder(wildcards.sample)}/segment"
    return {"overlay": f"{folder}/overlay.png", "phase_fractions": f"{folder}/phase_fractions.csv"}


def calibrate_input(wildcards):
    """The assembly the rectangle is cut from (calibrate.source: assembly): the sample's, or
    for a random mesostructure its first specimen's disc; none for the other sources."""
    if sample_config(wildcards)["calibrate"]["source"] != "assembly":
        return {}
    return {"assembly": assembly_path(wildcards.sample, SPECIMENS[wildcards.sample][0])}
