# Cluster runs: snakemake --profile profiles/slurm (needs snakemake-executor-plugin-slurm).
# Site keys live here only; rules declare portable threads, mem_mb and runtime.
executor: slurm
jobs: 100
default-resources:
  slurm_partition: "CHANGE_ME"
  slurm_account: "CHANGE_ME"
  mem_mb: 4000
  runtime: 120
