# Configuration checks and helpers shared by every rule file; no heavy imports here, since
# this runs while Snakemake parses the DAG.
import ctdem.config
import ctdem.costs
from ctdem.specimen.replicates import find_replicate


config.update(ctdem.config.validate_config(config, source="config (workflow/schemas/config.schema.yaml)"))
SAMPLE = ctdem.config.load_sample(config["sample"])
RESULTS = f"{config['results_dir']}/{SAMPLE['name']}"

# What a user asks for, by stage: the metrics (analyze.smk) and the report (report.smk) add
# their outputs under their own key; Snakemake finds every file they are made from.
FINAL_TARGETS = {}


def final_targets():
    """Every target the stages registered, in stage order."""
    return [path for paths in FINAL_TARGETS.values() for path in paths]


def assembly_of(wildcards):
    """The assembly the specimen ``wildcards.name`` is cut from: assembly.h5 for pack.seed,
    assembly_s<seed>.h5 for another seed of specimen.replicate_seeds (rule pack_seed)."""
    seed = find_replicate(config, wildcards.name).seed
    if seed is None or seed == config["pack"]["seed"]:
        return f"{RESULTS}/assembly.h5"
    return f"{RESULTS}/assembly_s{seed}.h5"


def diameter_mm(wildcards):
    """The disc diameter (mm) of the specimen ``wildcards.name``, from its name alone."""
    return find_replicate(config, wildcards.name).diameter_mm


def stage_runtime_min(stage):
    """The runtime (minutes) of a job of ``stage`` (ctdem.costs.STAGES), times its attempt."""
    return lambda wildcards, attempt: attempt * ctdem.costs.STAGES[stage].runtime_min
