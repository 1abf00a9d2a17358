# Stage 3: the disc specimens: specimen.replicates of each diameter in specimen.diameters_mm,
# one job each, named by what made them (ctdem.specimen.replicates), each cut from the
# assembly of its pack seed (assembly.h5 for pack.seed, assembly_s<seed>.h5 for the others).
from ctdem.specimen.replicates import NAME_PATTERN, specimen_names

SPECIMENS = specimen_names(config)


rule cut:
    input:
        assembly=assembly_of,
    output:
        specimen=f"{RESULTS}/specimen_{{name}}.h5",
        figure=f"{RESULTS}/specimen/specimen_{{name}}.png",
    log:
        f"logs/cut/{SAMPLE['name']}_{{name}}.log",
    params:
        config={"specimen": config["specimen"], "pack": {"seed": config["pack"]["seed"]}},
    wildcard_constraints:
        name=NAME_PATTERN,
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["cut"].mem_mb,
        runtime=stage_runtime_min("cut"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/cut.py"
