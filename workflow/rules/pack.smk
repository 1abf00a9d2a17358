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
        "logs/pack/{sample}.log",
    params:
        config={"pack": config["pack"]},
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
        "logs/pack/{sample}_s{seed}.log",
    params:
        config=lambda wildcards: {"pack": dict(config["pack"], seed=int(wildcards.seed))},
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["pack"].mem_mb,
        runtime=stage_runtime_min("pack"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/pack.py"
