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
from ctdem.specimen.replicates import NAME_PATTERN, find_replicate, specimen_names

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
# the specimens (sweep.diameters_mm x .replicates, else specimen's), cut once per sample
SPECIMEN_CONFIG = ctdem.sweep.specimen_config(config)
SPECIMENS = checked(lambda: specimen_names(SPECIMEN_CONFIG))
# the sweep's points (presets x material sets), each simulated under results/<sample>/<point>/
# named by its values (Paramspace); none without a sweep: results/<sample>/<specimen>/
POINT_CONFIGS = checked(lambda: ctdem.sweep.check_sweep(config, len(SAMPLES), CONFIG_SOURCE))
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


def _alternatives(names):
    """A wildcard constraint matching exactly ``names`` (nothing when there are none)."""
    return "|".join(re.escape(name) for name in names) or "(?!)"


wildcard_constraints:
    sample=_alternatives(SAMPLES),
    point=_alternatives(POINT_CONFIG),
    name=NAME_PATTERN,
    seed=r"\d+",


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


def run_files(wildcards, filename):
    """``filename`` of every specimen of the run ``wildcards`` names (sample, point)."""
    folder = run_folder(wildcards.sample, wildcards.get("point"))
    return [f"{folder}/{name}/{filename}" for name in SPECIMENS]


def run_config(wildcards):
    """The configuration a job of the run ``wildcards`` names is made with: its point's
    (preset, material set), else the configured one."""
    point = wildcards.get("point")
    return POINT_CONFIG[point] if point else config


def sample_of(wildcards):
    """The description of the sample ``wildcards.sample`` (a row of the samples sheet)."""
    return SAMPLES[wildcards.sample]


def replicate_of(wildcards):
    """What makes the specimen ``wildcards.name`` (ctdem.specimen.replicates.Replicate)."""
    return find_replicate(SPECIMEN_CONFIG, wildcards.name)


def assembly_of(wildcards):
    """The assembly the specimen ``wildcards.name`` is cut from: assembly.h5 for pack.seed,
    assembly_s<seed>.h5 for another seed of specimen.replicate_seeds (rule pack_seed)."""
    seed = replicate_of(wildcards).seed
    folder = run_folder(wildcards.sample)
    if seed is None or seed == config["pack"]["seed"]:
        return f"{folder}/assembly.h5"
    return f"{folder}/assembly_s{seed}.h5"


def diameter_mm(wildcards):
    """The disc diameter (mm) of the specimen ``wildcards.name``, from its name alone."""
    return replicate_of(wildcards).diameter_mm


def simulate_threads(wildcards):
    """Threads of the simulation of ``wildcards`` (ctdem.costs)."""
    return ctdem.costs.simulate_threads(diameter_mm(wildcards), run_config(wildcards))


def simulate_mem_mb(wildcards):
    """Memory (MB) of the simulation of ``wildcards`` (ctdem.costs)."""
    return ctdem.costs.simulate_mem_mb(diameter_mm(wildcards), run_config(wildcards))


def simulate_runtime_min(wildcards, attempt):
    """Runtime (minutes) of the simulation of ``wildcards``, times its attempt (ctdem.costs)."""
    return ctdem.costs.simulate_runtime_min(diameter_mm(wildcards), run_config(wildcards),
                                            attempt)


def stage_runtime_min(stage):
    """The runtime (minutes) of a job of ``stage`` (ctdem.costs.STAGES), times its attempt."""
    return lambda wildcards, attempt: attempt * ctdem.costs.STAGES[stage].runtime_min
