# The tiny configuration the test suite runs the real workflow on (tests/test_workflow.py), as
# the Snakemake workflow catalogue's CI does: `snakemake --directory .test -j2` from the
# repository root (the root Snakefile, this file as its config/config.yaml, paths relative
# to .test, results and logs under .test/):
# the sample slice, two small discs, defaults everywhere else.
samples: config/samples.tsv      # relative to .test, the working directory: the sample slice
results_dir: results
specimen:
  diameters_mm: [20, 30]
  replicates: [2, 1]              # D20: two replicates, the replicates' jobs
  replicate_angles_deg: [0, 90]   # their loading axes
  replicate_seeds: [0, 1]         # and pack seeds: the second from another matrix (assembly_s1.h5)
