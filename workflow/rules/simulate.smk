# Stage 4: the DEM Brazilian test of every specimen (ctdem.dem), one job per specimen.


rule simulate:
    input:
        specimen=f"{RESULTS}/specimen_{{name}}.h5",
    output:
        sim=f"{RESULTS}/{{name}}/sim.h5",
    log:
        f"logs/simulate/{SAMPLE['name']}_{{name}}.log",
    benchmark:
        f"logs/simulate/{SAMPLE['name']}_{{name}}.benchmark.tsv"
    params:
        config={"material": config["material"], "dem": config["dem"]},
    wildcard_constraints:
        name=NAME_PATTERN,
    threads: 1
    resources:
        mem_mb=2000,
        runtime=60,
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/simulate.py"
