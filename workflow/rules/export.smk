# VTK files for ParaView of every simulated specimen (ctdem export), one job per specimen.
# Not in the default target: `snakemake -j2 export_all` (or one results/<sample>/<name>/vtk).


rule export:
    input:
        sim=f"{RESULTS}/{{name}}/sim.h5",
    output:
        vtk=directory(f"{RESULTS}/{{name}}/vtk"),
    log:
        f"{LOGS}/export/{{sample}}_{{name}}.log",
    params:
        config=lambda wildcards: {"analysis": sample_config(wildcards)["analysis"]},
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["export"].mem_mb,
        runtime=stage_runtime_min("export"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/export.py"


use rule export as export_point with:
    input:
        sim=f"{RESULTS}/{{point}}/{{name}}/sim.h5",
    output:
        vtk=directory(f"{RESULTS}/{{point}}/{{name}}/vtk"),
    log:
        f"{LOGS}/export/{{sample}}_{{point}}_{{name}}.log",


rule export_all:
    input:
        replicates=[path for _, _, path in run_specimen_files("vtk")],
        spares=lambda wildcards: spare_files("vtk"),
