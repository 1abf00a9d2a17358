# Stage 3: the disc specimens of each sample: specimen.replicates (or sweep.replicates) of each
# diameter in specimen.diameters_mm (or sweep.diameters_mm), one job each, named by what made
# them (ctdem.specimen.replicates), each cut from the assembly of its pack seed (assembly.h5
# for pack.seed, assembly_s<seed>.h5 for the others). A job's params hold only what makes its
# own specimen, so more diameters or replicates leave the specimens already cut alone.
REPLICATE_LISTS = ("diameters_mm", "replicates", "replicate_angles_deg", "replicate_seeds",
                   "spares")


rule cut:
    input:
        assembly=assembly_of,
    output:
        specimen=f"{RESULTS}/specimen_{{name}}.h5",
        figure=f"{RESULTS}/specimen/specimen_{{name}}.png",
    log:
        f"{LOGS}/cut/{{sample}}_{{name}}.log",
    params:
        config=lambda wildcards: {
            "specimen": {
                key: value
                for key, value in sample_config(wildcards)["specimen"].items()
                if key not in REPLICATE_LISTS
            },
            "pack": {"seed": sample_config(wildcards)["pack"]["seed"]},
        },
        replicate=lambda wildcards: replicate_of(wildcards)._asdict(),
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["cut"].mem_mb,
        runtime=stage_runtime_min("cut"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/cut.py"
