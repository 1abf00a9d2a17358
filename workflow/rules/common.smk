# Configuration checks and helpers shared by every rule file; no heavy imports here, since
# this runs while Snakemake parses the DAG.
import ctdem.config


config.update(ctdem.config.validate_config(config, source="config (workflow/schemas/config.schema.yaml)"))
SAMPLE = ctdem.config.load_sample(config["sample"])
RESULTS = f"{config['results_dir']}/{SAMPLE['name']}"

# What a user asks for, by stage: the metrics (analyze.smk) and the report (report.smk) add
# their outputs under their own key; Snakemake finds every file they are made from.
FINAL_TARGETS = {}


def final_targets():
    """Every target the stages registered, in stage order."""
    return [path for paths in FINAL_TARGETS.values() for path in paths]
