# Stage 2: phase map -> assembly of spheres (rigid aggregate clusters + matrix packing).


rule pack:
    input:
        phases=f"{RESULTS}/phases.h5",
    output:
        assembly=f"{RESULTS}/assembly.h5",
        figure=f"{RESULTS}/pack/assembly.png",
        grading=f"{RESULTS}/pack/grading.png",
        report=f"{RESULTS}/pack/pack_report.json",
    log:
        f"{LOGS}/pack/{{sample}}.log",
    params:
        config=lambda wildcards: {"pack": sample_config(wildcards)["pack"]},
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["pack"].mem_mb,
        runtime=stage_runtime_min("pack"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/pack.py"


rule pack_seed:
    """Another matrix packed around the same grains (pack seed ``seed``), for replicates that
    specimen.replicate_seeds cuts from it."""
    input:
        phases=f"{RESULTS}/phases.h5",
    output:
        assembly=f"{RESULTS}/assembly_s{{seed}}.h5",
        figure=f"{RESULTS}/pack/s{{seed}}/assembly.png",
        grading=f"{RESULTS}/pack/s{{seed}}/grading.png",
        report=f"{RESULTS}/pack/s{{seed}}/pack_report.json",
    log:
        f"{LOGS}/pack/{{sample}}_s{{seed}}.log",
    params:
        config=lambda wildcards: {
            "pack": dict(sample_config(wildcards)["pack"], seed=int(wildcards.seed))
        },
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["pack"].mem_mb,
        runtime=stage_runtime_min("pack"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/pack.py"


rule pack_random:
    """A disc of the random mesostructure of pack.random (a samples-sheet row with image
    random), of one specimen's diameter and pack seed: ``ctdem pack --random``."""
    output:
        assembly=f"{RESULTS}/assembly_D{{diameter}}_s{{seed}}.h5",
        figure=f"{RESULTS}/pack/D{{diameter}}_s{{seed}}/assembly.png",
        grading=f"{RESULTS}/pack/D{{diameter}}_s{{seed}}/grading.png",
        report=f"{RESULTS}/pack/D{{diameter}}_s{{seed}}/pack_report.json",
    log:
        f"{LOGS}/pack/{{sample}}_D{{diameter}}_s{{seed}}.log",
    params:
        config=lambda wildcards: {
            "pack": dict(sample_config(wildcards)["pack"], seed=int(wildcards.seed))
        },
        diameter_mm=lambda wildcards: float(wildcards.diameter),
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["pack"].mem_mb,
        runtime=stage_runtime_min("pack"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/pack_random.py"

