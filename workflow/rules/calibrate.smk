# ctdem calibrate: the micro-parameters whose virtual tests meet calibrate.targets, from the
# sample's assembly (calibrate.source: assembly), a random packing or a lattice.
# Not in the default target: `snakemake -j2 calibrate`; then give the file to the study,
# `snakemake -j2 --configfile RESULTS/calibrate/calibration.yaml`.

CALIBRATE_INPUT = (
    {"assembly": f"{RESULTS}/assembly.h5"}
    if config["calibrate"]["source"] == "assembly"
    else {}
)


rule calibrate:
    input:
        **CALIBRATE_INPUT,
    output:
        calibration=f"{RESULTS}/calibrate/calibration.yaml",
    log:
        f"logs/calibrate/{SAMPLE['name']}.log",
    params:
        config={
            key: config[key] for key in ("calibrate", "material", "dem", "pack")
        },
    threads: 1
    resources:
        # a few thousand particles, one test set every few seconds (README "Calibrate")
        mem_mb=2000,
        runtime=lambda wildcards, attempt: attempt * 60,
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/calibrate.py"
