# ctdem: a micro-CT slice of concrete to a size-effect report of the Brazilian test.
from snakemake.utils import min_version

min_version("8.0")


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"


rule all:
    default_target: True
    input:
        final_targets(),
