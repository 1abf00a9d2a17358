# The CT series at the paper's matrix (config/paper.yaml's grading, d_min 0.35 mm), D = 50 mm only:
# the reference row of config/paper/resolution.tsv.
specimen:
  diameters_mm: [50]
