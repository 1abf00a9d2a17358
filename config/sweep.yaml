# A sweep over the bundled sample: 3 diameters x 3 replicates x 2 presets x 2 material sets,
# 36 simulations, each under results/mortar/preset~<p>_material~<m>/<specimen>/ (the cuts are
# shared by every point). The same command runs it on a laptop and on a cluster:
#   snakemake -j2 --configfile config/sweep.yaml
#   snakemake --profile profiles/slurm --configfile config/sweep.yaml
# Keys: config/README.md, `sweep`. Everything not given here is config/config.yaml's.
sweep:
  diameters_mm: [30, 38, 45]
  replicates: 3
  presets: [fast, accurate]          # src/ctdem/dem/presets.yaml; BENCHMARKS.md trade
  material_sets:
    paper: {}                        # the configured material (the paper's CT series)
    weak-itz: {itz_T_MPa: 10.0, itz_C_MPa: 56.0}   # half the ITZ's bond strengths
  max_simulations: 100
