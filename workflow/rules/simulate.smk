# Stage 4: the DEM Brazilian test of every specimen (ctdem.dem), one job per specimen.
# Threads, memory and runtime from the cost model (ctdem.costs), known from the specimen's
# name before it is cut. A job killed at its time limit (or by anything else) leaves the
# checkpoint <name>/sim.ckpt.h5 beside its output, not an output itself, so Snakemake keeps
# it; the rerun (or the profile's retry, with twice the runtime) resumes from it
# (workflow/scripts/simulate.py passes resume=True).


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
    threads: lambda wildcards: ctdem.costs.simulate_threads(diameter_mm(wildcards), config)
    resources:
        mem_mb=lambda wildcards: ctdem.costs.simulate_mem_mb(diameter_mm(wildcards), config),
        runtime=lambda wildcards, attempt: ctdem.costs.simulate_runtime_min(
            diameter_mm(wildcards), config, attempt
        ),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/simulate.py"
