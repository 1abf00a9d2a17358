# Stage 3: one disc specimen per diameter in specimen.diameters_mm, cut from one assembly.


rule cut:
    input:
        assembly=f"{RESULTS}/assembly.h5",
    output:
        specimen=f"{RESULTS}/specimen_D{{d}}.h5",
        figure=f"{RESULTS}/specimen/specimen_D{{d}}.png",
    log:
        f"logs/cut/{SAMPLE['name']}_D{{d}}.log",
    params:
        config={"specimen": config["specimen"]},
    wildcard_constraints:
        d=r"\d+(\.\d+)?",
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/cut.py"
