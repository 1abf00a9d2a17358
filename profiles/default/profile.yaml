# Local runs: loaded by itself by snakemake.
cores: 2
printshellcmds: true
show-failed-logs: true
