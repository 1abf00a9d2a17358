# Spares (specimen.spares, ctdem.specimen.spares): a replicate the size-effect fit leaves out is
# replaced by a spare at the same loading axis and centre, cut from another matrix packed
# around the same grains, as a laboratory tests another disc when one does not split from
# its centre. One checkpoint per round: round 1 judges the replicates, round r + 1 the spares
# of round r; each round's spares are cut, simulated and analysed side by side, and the
# reports and the table across samples take every test (tested_specimens, common.smk).

# A round reads a few metrics.json in seconds: on a cluster it runs where Snakemake runs.
localrules:
    spares,


checkpoint spares:
    input:
        metrics=tested_before,
    output:
        spares=f"{RESULTS}/spares/round{{round}}.json",
    log:
        f"{LOGS}/spares/{{sample}}_round{{round}}.log",
    params:
        config=lambda wildcards: {
            "specimen": SPECIMEN_CONFIG[wildcards.sample]["specimen"],
            "pack": {"seed": SPECIMEN_CONFIG[wildcards.sample]["pack"]["seed"]},
            "report": {
                "fit_failure_modes": SPECIMEN_CONFIG[wildcards.sample]["report"][
                    "fit_failure_modes"
                ]
            },
        },
    threads: 1
    resources:
        mem_mb=ctdem.costs.STAGES["spares"].mem_mb,
        runtime=stage_runtime_min("spares"),
    conda:
        "../envs/ctdem.yaml"
    script:
        "../scripts/spares.py"
