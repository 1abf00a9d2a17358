# The CT series' resolution variant (Sect. 4: d_min 0.35 -> 0.10 mm left the peak unchanged),
# merged over config/paper.yaml for the sample `ct-dmin0.10` of config/paper/samples.tsv: the
# same slice, matrix spheres from 0.10 mm (5 % of the matrix's solid area in 0.10-0.35 mm,
# which doubles the sphere count), D = 50 mm only.
pack:
  matrix_grading:
    - {d_min_mm: 0.1, d_max_mm: 0.35, percent: 5.0}
    - {d_min_mm: 0.35, d_max_mm: 0.5, percent: 8.6}
    - {d_min_mm: 0.5, d_max_mm: 1.0, percent: 28.8}
    - {d_min_mm: 1.0, d_max_mm: 2.0, percent: 57.6}
specimen:
  diameters_mm: [50]
