# Stage 3: the disc specimens, cut from one assembly: specimen.replicates of each diameter in
# specimen.diameters_mm, one job each, named by what made them (ctdem.specimen.replicates).
from ctdem.specimen.replicates import NAME_PATTERN, specimen_names

SPECIMENS = specimen_names(config)


rule cut:
    input:
        assembly=f"{RESULTS}/assembly.h5",
    output:
        specimen=f"{RESULTS}/specimen_{{name}}.h5",
        figure=f"{RESULTS}/specimen/specimen_{{name}}.png",
    log:
        f"logs/cut/{SAMPLE['name']}_{{name}}.log",
    params:
        config={"specimen": config["specimen"], "pack": {"seed": config["pack"]["seed"]}},
    wildcard_constraints:
        name=NAME_PATTERN,
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/cut.py"
