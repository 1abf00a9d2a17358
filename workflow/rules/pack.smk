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
        f"logs/pack/{SAMPLE['name']}.log",
    params:
        config={"pack": config["pack"]},
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/pack.py"
