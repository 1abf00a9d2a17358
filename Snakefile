# ctdem: a micro-CT slice of concrete to a size-effect report of the Brazilian test.
from snakemake.utils import min_version

min_version("8.0")


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/segment.smk"
include: "workflow/rules/pack.smk"
include: "workflow/rules/cut.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/analyze.smk"
include: "workflow/rules/spares.smk"
include: "workflow/rules/export.smk"
include: "workflow/rules/calibrate.smk"
include: "workflow/rules/report.smk"


rule all:
    default_target: True
    input:
        final_targets(),
