# Stage 4: the DEM Brazilian test of every specimen (ctdem.dem), one job per specimen: with
# the configured dem and material (rule simulate), or at each point of a sweep, a preset and
# a material set, under results/<sample>/<point>/ (rule simulate_point).
# Threads, memory and runtime from the cost model (ctdem.costs), known from the specimen's
# name and the run's configuration before it is cut. A job killed at its time limit (or by
# anything else) leaves the checkpoint <name>/sim.ckpt.h5 beside its output, not an output
# itself, so Snakemake keeps it; the rerun (or the profile's retry, with twice the runtime)
# resumes from it (workflow/scripts/simulate.py passes resume=True).


rule simulate:
    input:
        specimen=f"{RESULTS}/specimen_{{name}}.h5",
    output:
        sim=f"{RESULTS}/{{name}}/sim.h5",
    log:
        f"{LOGS}/simulate/{{sample}}_{{name}}.log",
    benchmark:
        f"{LOGS}/simulate/{{sample}}_{{name}}.benchmark.tsv"
    params:
        config=lambda wildcards: {
            key: run_config(wildcards)[key] for key in ("material", "dem")
        },
    threads: simulate_threads
    resources:
        mem_mb=simulate_mem_mb,
        runtime=simulate_runtime_min,
        expected_runtime_s=simulate_expected_runtime_s,
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/simulate.py"


use rule simulate as simulate_point with:
    output:
        sim=f"{RESULTS}/{{point}}/{{name}}/sim.h5",
    log:
        f"{LOGS}/simulate/{{sample}}_{{point}}_{{name}}.log",
    benchmark:
        f"{LOGS}/simulate/{{sample}}_{{point}}_{{name}}.benchmark.tsv"
