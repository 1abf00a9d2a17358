# Stage 6: the size-effect report of each sample over all its specimens (ctdem.report), of
# the configured run (rule report: results/<sample>/report.pdf) or of each point of a sweep
# (rule report_point: results/<sample>/<point>/report.pdf); and one table across them all,
# the replicates of every sample of a series pooled (rule size_effect: results/size_effect.csv
# and results/replicates.csv, which says the sample and the slice of every replicate).
from ctdem.formats.speed_accuracy import pareto_figures


rule report:
    input:
        unpack(segment_figures_of),
        metrics=lambda wildcards: run_files(wildcards, "metrics.json"),
        sims=lambda wildcards: run_files(wildcards, "sim.h5"),
        packing=pack_figures_of,
        experiments=config["report"]["experiments_csv"] or [],
        reference=config["report"]["reference_csv"] or [],
        speed_accuracy=config["report"]["speed_accuracy_csv"] or [],
        speed_figures=pareto_figures(config["report"]["speed_accuracy_csv"]),
    output:
        pdf=report(
            f"{RESULTS}/report.pdf",
            caption="../report/report_pdf.rst",
            category="Report",
            subcategory="{sample}",
        ),
        tables=report(
            directory(f"{RESULTS}/tables"),
            patterns=["{name}.csv"],
            caption="../report/tables.rst",
            category="Tables",
            subcategory="{sample}",
        ),
        figures=report(
            directory(f"{RESULTS}/figures"),
            patterns=["{name}.png"],
            caption="../report/figures.rst",
            category="Figures",
            subcategory="{sample}",
        ),
    log:
        f"{LOGS}/report/{{sample}}.log",
    params:
        config=lambda wildcards: {
            key: value for key, value in run_config(wildcards).items() if key != "sweep"
        },
        sample=sample_of,
    threads: 2  # the PNGs are written by a second process beside the PDF (ctdem.report.pngs)
    resources:
        mem_mb=lambda wildcards, input: ctdem.costs.report_mem_mb(len(input.metrics)),
        runtime=lambda wildcards, input, attempt: ctdem.costs.report_runtime_min(
            len(input.metrics), attempt
        ),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/report.py"


use rule report as report_point with:
    output:
        pdf=report(
            f"{RESULTS}/{{point}}/report.pdf",
            caption="../report/report_pdf.rst",
            category="Report",
            subcategory="{sample} {point}",
        ),
        tables=report(
            directory(f"{RESULTS}/{{point}}/tables"),
            patterns=["{name}.csv"],
            caption="../report/tables.rst",
            category="Tables",
            subcategory="{sample} {point}",
        ),
        figures=report(
            directory(f"{RESULTS}/{{point}}/figures"),
            patterns=["{name}.png"],
            caption="../report/figures.rst",
            category="Figures",
            subcategory="{sample} {point}",
        ),
    log:
        f"{LOGS}/report/{{sample}}_{{point}}.log",


rule size_effect:
    input:
        metrics=lambda wildcards: [path for _, _, path in tested_files("metrics.json")],
    output:
        table=f"{RESULTS_DIR}/size_effect.csv",
        replicates=f"{RESULTS_DIR}/replicates.csv",
    log:
        f"{LOGS}/report/size_effect.log",
    params:
        origins=run_origins(),
        config={"report": config["report"]},
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["size_effect"].mem_mb,
        runtime=stage_runtime_min("size_effect"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/size_effect.py"


# tables/ and figures/ are made with each report.
FINAL_TARGETS["report"] = [f"{folder}/report.pdf" for _, _, folder in run_dirs()] + [
    f"{RESULTS_DIR}/size_effect.csv"
]
