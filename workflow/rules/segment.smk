# Stage 1: each sample's CT slice (a row of the samples sheet: image, pixel size, slice of a
# stack) -> phase map (phases.h5) and its overlay and tables; with
# segment.labels, .strokes or .model, those files are inputs too, and a model trained from
# strokes is an output (segment/model.joblib).
SEGMENT = config["segment"]
SEGMENT_TRAINS = SEGMENT.get("method") == "trained" and not SEGMENT.get("model")


rule segment:
    input:
        image=lambda wildcards: sample_of(wildcards)["image"],
        **{key: SEGMENT[key] for key in ("labels", "model") if SEGMENT.get(key)},
        **({"strokes": SEGMENT["strokes"]} if SEGMENT_TRAINS and SEGMENT.get("strokes") else {}),
    output:
        phases=f"{RESULTS}/phases.h5",
        overlay=f"{RESULTS}/segment/overlay.png",
        fractions=f"{RESULTS}/segment/phase_fractions.csv",
        aggregates=f"{RESULTS}/segment/aggregates.csv",
        **({"model": f"{RESULTS}/segment/model.joblib"} if SEGMENT_TRAINS else {}),
    log:
        f"{LOGS}/segment/{{sample}}.log",
    params:
        config={"segment": config["segment"]},
        pixel_size_mm=lambda wildcards: sample_of(wildcards)["pixel_size_mm"],
        pixel_size_is_assumption=lambda wildcards: sample_of(wildcards)["pixel_size_is_assumption"],
        slice=lambda wildcards: sample_of(wildcards)["slice"],
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["segment"].mem_mb,
        runtime=stage_runtime_min("segment"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/segment.py"
