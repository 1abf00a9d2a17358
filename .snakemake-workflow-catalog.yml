# The Snakemake workflow catalogue's description of this workflow
# (https://snakemake.github.io/snakemake-workflow-catalog/): how it is run.
usage:
  mandatory-flags:
    desc: >
      None: `snakemake -j2` runs the samples of config/samples.tsv (the bundled sample)
      with config/config.yaml (every key and the sheet's columns in config/README.md);
      `--configfile config/sweep.yaml` runs a sweep, `--configfile config/paper.yaml` the
      paper's study.
    flags: ""
  software-stack-deployment:
    conda: true
    singularity: false
    singularity+conda: false
  report: false
