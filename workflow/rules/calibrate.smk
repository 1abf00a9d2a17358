# ctdem calibrate: the micro-parameters whose virtual tests meet calibrate.targets, from the
# sample's assembly (calibrate.source: assembly; of a random mesostructure, its first
# specimen's disc), a random packing or a lattice, with the sample's own configuration.
# Not in the default target: `snakemake -j2 calibrate` (every sample of the sheet); then give
# the file to the study, `snakemake -j2 --configfile results/<sample>/calibrate/calibration.yaml`.



rule calibrate_sample:
    input:
        unpack(calibrate_input),
    output:
        calibration=f"{RESULTS}/calibrate/calibration.yaml",
    log:
        f"{LOGS}/calibrate/{{sample}}.log",
    params:
        config=lambda wildcards: {
            key: sample_config(wildcards)[key]
            for key in ("calibrate", "material", "dem", "pack")
        },
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["calibrate"].mem_mb,
        runtime=stage_runtime_min("calibrate"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/calibrate.py"


rule calibrate:
    input:
        [f"{RESULTS_DIR}/{sample}/calibrate/calibration.yaml" for sample in SAMPLES],
