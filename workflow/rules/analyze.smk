# Stage 5: metrics of every simulated specimen (ctdem.analysis), one job per specimen.


rule analyze:
    input:
        sim=f"{RESULTS}/{{name}}/sim.h5",
    output:
        metrics=f"{RESULTS}/{{name}}/metrics.json",
        row=f"{RESULTS}/{{name}}/metrics.csv",
    log:
        f"logs/analyze/{SAMPLE['name']}_{{name}}.log",
    params:
        config={"analysis": config["analysis"]},
    wildcard_constraints:
        name=NAME_PATTERN,
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["analyze"].mem_mb,
        runtime=stage_runtime_min("analyze"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/analyze.py"


FINAL_TARGETS["analyze"] = [f"{RESULTS}/{name}/metrics.json" for name in SPECIMENS]
