# The paper's size series (Sect. 8, DIGEST.md), merged over config/paper.yaml for the sample
# `random` of config/paper/samples.tsv: random mesostructures (pack.random of
# config/paper.yaml: its grading with 50 % aggregates 2-12 mm), one packed per specimen as a
# disc of its diameter, three pack seeds each.
specimen:
  diameters_mm: [74, 100, 150, 290]
  replicates: 3
  replicate_seeds: [0, 1, 2]
  loading: plates                 # rows of stiff spheres, width b = D/6: 12.3, 16.7, 25, 48.3 mm
  spares: 0                       # under plates every disc fails at a pole: a spare would too
  plate_width_fraction: 0.16666666666666666
  cmod_kind: spheres              # two spheres 65 mm apart (scaled to 0.8 D below 81 mm)
  cmod_gauge_mm: 65
material:
  matrix_E_GPa: 11.0
  itz_E_GPa: 8.8
  matrix_T_MPa: 40.0
  matrix_C_MPa: 140.0
  itz_T_MPa: 36.0
  itz_C_MPa: 112.0
