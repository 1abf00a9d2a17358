# Stage 5: metrics of every simulated specimen (ctdem.analysis), one job per diameter.


rule analyze:
    input:
        sim=f"{RESULTS}/D{{d}}/sim.h5",
    output:
        metrics=f"{RESULTS}/D{{d}}/metrics.json",
        row=f"{RESULTS}/D{{d}}/metrics.csv",
    log:
        f"logs/analyze/{SAMPLE['name']}_D{{d}}.log",
    params:
        config={"analysis": config["analysis"]},
    wildcard_constraints:
        d=r"\d+(\.\d+)?",
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/analyze.py"


FINAL_TARGETS["analyze"] = [
    f"{RESULTS}/D{d:g}/metrics.json" for d in config["specimen"]["diameters_mm"]
]
