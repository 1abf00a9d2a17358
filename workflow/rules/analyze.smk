# Stage 5: metrics of every simulated specimen (ctdem.analysis), one job per specimen, of the
# configured run (rule analyze) or of a sweep's point (rule analyze_point).


rule analyze:
    input:
        sim=f"{RESULTS}/{{name}}/sim.h5",
    output:
        metrics=f"{RESULTS}/{{name}}/metrics.json",
        row=f"{RESULTS}/{{name}}/metrics.csv",
    log:
        f"{LOGS}/analyze/{{sample}}_{{name}}.log",
    params:
        config=lambda wildcards: {"analysis": sample_config(wildcards)["analysis"]},
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["analyze"].mem_mb,
        runtime=stage_runtime_min("analyze"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/analyze.py"


use rule analyze as analyze_point with:
    input:
        sim=f"{RESULTS}/{{point}}/{{name}}/sim.h5",
    output:
        metrics=f"{RESULTS}/{{point}}/{{name}}/metrics.json",
        row=f"{RESULTS}/{{point}}/{{name}}/metrics.csv",
    log:
        f"{LOGS}/analyze/{{sample}}_{{point}}_{{name}}.log",


FINAL_TARGETS["analyze"] = [
    path for _, _, path in run_specimen_files("metrics.json")
]
