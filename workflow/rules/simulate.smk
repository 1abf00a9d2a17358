# Stage 4: the DEM Brazilian test of every specimen (ctdem.dem), one job per diameter.


rule simulate:
    input:
        specimen=f"{RESULTS}/specimen_D{{d}}.h5",
    output:
        sim=f"{RESULTS}/D{{d}}/sim.h5",
    log:
        f"logs/simulate/{SAMPLE['name']}_D{{d}}.log",
    benchmark:
        f"logs/simulate/{SAMPLE['name']}_D{{d}}.benchmark.tsv"
    params:
        config={"material": config["material"], "dem": config["dem"]},
    wildcard_constraints:
        d=r"\d+(\.\d+)?",
    threads: 1
    resources:
        mem_mb=2000,
        runtime=60,
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/simulate.py"
