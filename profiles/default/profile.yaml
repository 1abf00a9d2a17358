# Local runs: loaded by itself by snakemake.
cores: 2
printshellcmds: true
show-failed-logs: true
# every stage writes its outputs atomically, so a job marked incomplete was killed: rerun it
rerun-incomplete: true
