# ctdem default configuration: the sample slice, quick enough for a laptop.
# Every key and its bounds: workflow/schemas/config.schema.yaml. Missing keys take defaults.
samples: config/samples.tsv       # one row per CT slice: the bundled sample (results/mortar/)
results_dir: results

# Stage 1 (ctdem.segment): defaults suit the sample; all keys in the schema.
segment:
  roi: auto                       # dark regions >= outside_min_diameter_mm are outside (255)
  bias_correction: radial         # the sample's beam-hardening bias is radial
  threshold_method: otsu_midpoint
  min_aggregate_diameter_mm: 2.0
  min_void_diameter_mm: 1.0

# Stage 2 and 3 (ctdem.pack, ctdem.specimen): the sample's 50 x 60 mm field gives discs up to
# 45 mm; three replicates of each diameter, replicate k loaded along the axis at 60 k deg and
# cut from the matrix packed with seed pack.seed + k around the same grains: no two share one.
pack:
  seed: 0
  matrix_grading:                 # share of the solid area; linear in d inside each class
    - {d_min_mm: 0.35, d_max_mm: 0.5, percent: 9.1}
    - {d_min_mm: 0.5, d_max_mm: 1.0, percent: 30.3}
    - {d_min_mm: 1.0, d_max_mm: 2.0, percent: 60.6}
  cluster_sphere_diameter_mm: 1.0
  mass_rule: union
specimen:
  diameters_mm: [30, 38, 45]      # D = 25 mm (2.5 x the longest grain) did not split centrally
  replicates: 3
  replicate_seeds: distinct       # replicate k: axis at k 180/n deg, pack seed k (BENCHMARKS.md)
  spares: 2                       # a disc that does not split from its centre is replaced
  loading: strips                 # bearing strips of width D/4: the discs split in the centre
  cmod_kind: areas

# Stages 5 and 6 (ctdem.analysis, ctdem.report): fit windows and thresholds fixed so that
# alpha and the FPZ width compare across diameters (methods in the report's Methods page).
analysis:
  alpha_upper: 0.9                # alpha: line through sigma in [0.6, 0.9] sigma_max after the peak
  alpha_lower: 0.6
  alpha_cmod_unit: permille       # sigma [MPa] against CMOD/D [per mille]
  fpz_state: post80               # FPZ width at 0.8 P_max after the peak, as the paper
  fpz_strip_mm: 10.0
  strong_force_fraction: 0.5
report:
  size_effect_model: auto         # Bazant's law; + residual term from 4 diameters on
  experiments_csv: null           # CSV of D_mm, sigma_MPa measured, plotted against the fit
  speed_accuracy_csv: benchmarks/trade/speed_accuracy.csv  # the knobs' trade (benchmarks/trade)

# Stage 4 (ctdem.dem): the paper's CT-series contact law (DIGEST.md) and the numerics of the
# Brazilian test. CMOD control at 2 mm/s: against 1 mm/s it moves sigma_max of the nine sample
# discs no more than a 1 % change of dt does (chaos, not rate), at 0.58 of the particle-steps;
# 4 mm/s turned 4 of 9 discs from central splits to mixed (BENCHMARKS.md, loading rate).
material:
  stiffness_rule: pair            # kn = E_pair 2RaRb/(Ra+Rb): matrix 15 GPa, ITZ 12 GPa
  matrix_E_GPa: 15.0
  itz_E_GPa: 12.0
  nu: 0.2
  matrix_T_MPa: 25.0
  matrix_C_MPa: 140.0
  itz_T_MPa: 20.0
  itz_C_MPa: 112.0
  friction_deg: 18.0
  density_kg_m3: 2600.0
  bond_tolerance: null            # 1 + the packing's pack.bond_tolerance hint in the specimen
dem:
  control: cmod
  cmod_rate_m_s: 0.002
  servo_max_velocity_m_s: 0.01
  damping: 0.08
  dt_s: null                      # 0.8 x the global-stiffness critical step
  dt_safety: 0.8
  stop_fraction: 0.5               # past 0.6 P_max (alpha), or CMOD grown by 1e-3 D since the peak
  yade_compat: false
