# The paper's study with the bonds' strengths T min(R) L and C min(R) L (material.bond_capacity
# radius_length; L = pack.thickness_mm, 1 mm) instead of its T min(R)^2, in a results folder of
# its own; given after config/paper.yaml:
#   snakemake results/paper-radius-length/ct/report.pdf --configfile config/paper.yaml \
#       config/paper/radius-length.yaml -j2
# BENCHMARKS.md ## paper, "the bond capacity against the paper's numbers", says what it changes.
results_dir: results/paper-radius-length
material:
  bond_capacity: radius_length
