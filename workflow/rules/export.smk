# VTK files for ParaView of every simulated specimen (ctdem export), one job per specimen.
# Not in the default target: `snakemake -j2 export_all` (or one RESULTS/<name>/vtk).


rule export:
    input:
        sim=f"{RESULTS}/{{name}}/sim.h5",
    output:
        vtk=directory(f"{RESULTS}/{{name}}/vtk"),
    log:
        f"logs/export/{SAMPLE['name']}_{{name}}.log",
    params:
        config={"analysis": config["analysis"]},
    wildcard_constraints:
        name=NAME_PATTERN,
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["export"].mem_mb,
        runtime=stage_runtime_min("export"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/export.py"


rule export_all:
    input:
        expand(f"{RESULTS}/{{name}}/vtk", name=SPECIMENS),
