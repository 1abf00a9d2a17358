# Stage 6: the size-effect report over every specimen, all replicates (ctdem.report).
from ctdem.formats.speed_accuracy import pareto_figures

REPORT_DIR = config["results_dir"]


rule report:
    input:
        metrics=expand(f"{RESULTS}/{{name}}/metrics.json", name=SPECIMENS),
        sims=expand(f"{RESULTS}/{{name}}/sim.h5", name=SPECIMENS),
        overlay=f"{RESULTS}/segment/overlay.png",
        assembly=f"{RESULTS}/pack/assembly.png",
        grading=f"{RESULTS}/pack/grading.png",
        phase_fractions=f"{RESULTS}/segment/phase_fractions.csv",
        experiments=config["report"]["experiments_csv"] or [],
        speed_accuracy=config["report"]["speed_accuracy_csv"] or [],
        speed_figures=pareto_figures(config["report"]["speed_accuracy_csv"]),
    output:
        pdf=report(
            f"{REPORT_DIR}/report.pdf",
            caption="../report/report_pdf.rst",
            category="Report",
        ),
        tables=report(
            directory(f"{REPORT_DIR}/tables"),
            patterns=["{name}.csv"],
            caption="../report/tables.rst",
            category="Tables",
        ),
        figures=report(
            directory(f"{REPORT_DIR}/figures"),
            patterns=["{name}.png"],
            caption="../report/figures.rst",
            category="Figures",
        ),
    log:
        f"logs/report/{SAMPLE['name']}.log",
    params:
        config=config,
        sample=SAMPLE,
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


# tables/ and figures/ are made with it.
FINAL_TARGETS["report"] = [f"{REPORT_DIR}/report.pdf"]
