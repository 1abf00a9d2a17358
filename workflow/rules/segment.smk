# Stage 1: the sample's CT slice -> phase map (phases.h5) and its overlay and tables.


rule segment:
    input:
        image=SAMPLE["image"],
    output:
        phases=f"{RESULTS}/phases.h5",
        overlay=f"{RESULTS}/segment/overlay.png",
        fractions=f"{RESULTS}/segment/phase_fractions.csv",
        aggregates=f"{RESULTS}/segment/aggregates.csv",
    log:
        f"logs/segment/{SAMPLE['name']}.log",
    params:
        config={"segment": config["segment"]},
        pixel_size_mm=SAMPLE["pixel_size_mm"],
        pixel_size_is_assumption=bool(SAMPLE.get("pixel_size_is_assumption", False)),
        slice=SAMPLE["slice"],
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/segment.py"
