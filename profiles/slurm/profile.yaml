# Cluster runs: snakemake --profile profiles/slurm (needs snakemake-executor-plugin-slurm:
# pip install "ctdem[slurm]"). Rules declare threads, mem_mb (MB) and runtime (minutes) from
# the cost model, ctdem.costs; only what belongs to a site is here.
executor: slurm
jobs: 100
# Your site's keys: uncomment and fill in, or give them on the command line
# (snakemake --profile profiles/slurm --default-resources slurm_account=ACCOUNT
# slurm_partition=PARTITION). Left out, the plugin picks your default account (it warns) and
# Slurm the cluster's default partition.
# default-resources:
#   slurm_account: YOUR_ACCOUNT
#   slurm_partition: YOUR_PARTITION
# Short jobs go to the scheduler in batches: up to 20 cut and 40 analyze jobs (of the plain
# run or of a sweep's points) in one Slurm job each; `cores` caps a batch at 4 jobs at a time on its node (Snakemake runs the rest
# after them and adds their runtimes to the batch's).
groups:
  cut: cut_batch
  analyze: analyze_batch
  analyze_point: analyze_batch
group-components:
  cut_batch: 20
  analyze_batch: 40
cores: 4
# A simulation killed at its time limit is submitted again with twice the runtime and
# resumes from its checkpoint (results/<sample>/<name>/sim.ckpt.h5).
retries: 1
# every stage writes its outputs atomically, so a job marked incomplete was killed: rerun it
rerun-incomplete: true
latency-wait: 60
printshellcmds: true
show-failed-logs: true
