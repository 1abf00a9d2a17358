# Configuration checks and helpers shared by every rule.
import ctdem.config
from ctdem.report.pdf import speed_figures


config.update(ctdem.config.validate_config(config, source="config (workflow/schemas/config.schema.yaml)"))
SAMPLE = ctdem.config.load_sample(config["sample"])
RESULTS = f"{config['results_dir']}/{SAMPLE['name']}"

# Each stage's rule file adds the outputs `rule all` must build under its own key.
FINAL_TARGETS = {}


def final_targets():
    """Every target the stages registered, in stage order."""
    return [path for paths in FINAL_TARGETS.values() for path in paths]
