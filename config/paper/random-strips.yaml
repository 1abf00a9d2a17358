# The paper's random series (config/paper/random.yaml) at D = 74 and 100 (x 6 seeds), 150 (x 3)
# and 290 mm (x 2) under bearing strips
# (b = D/4, bedded, as the CT series) instead of its plates, which crush these discs' poles
# (BENCHMARKS.md ## paper): config/paper/random-strips.tsv, with
#   snakemake results/random-strips/random-strips/report.pdf --configfile config/paper.yaml \
#       --config samples=config/paper/random-strips.tsv results_dir=results/random-strips -j2
specimen:
  diameters_mm: [74, 100, 150, 290]
  replicates: [6, 6, 3, 2]
  replicate_seeds: [0, 1, 2, 3, 4, 5]
  loading: strips                 # bearing strips b = D/4 bedded on the disc, as the CT series
  cmod_kind: spheres              # two spheres 65 mm apart (scaled to 0.8 D below 81 mm)
  cmod_gauge_mm: 65
material:
  matrix_E_GPa: 11.0
  itz_E_GPa: 8.8
  matrix_T_MPa: 40.0
  matrix_C_MPa: 140.0
  itz_T_MPa: 36.0
  itz_C_MPa: 112.0
