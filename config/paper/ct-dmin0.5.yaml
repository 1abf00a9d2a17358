# The CT series with a coarser matrix, spheres from 0.5 mm (the 1-2 mm band keeps its share of the
# paper's grading, two thirds), D = 50 mm only: a row of config/paper/resolution.tsv.
pack:
  matrix_grading:
    - {d_min_mm: 0.5, d_max_mm: 1.0, percent: 33.3}
    - {d_min_mm: 1.0, d_max_mm: 2.0, percent: 66.7}
specimen:
  diameters_mm: [50]
