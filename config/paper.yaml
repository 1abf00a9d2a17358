# ctdem at the scale of the reference paper (Suchorzewski et al. 2018, shared/paper/DIGEST.md).
# Organised by stage section; each stage's engineer keeps its own section. Keys and bounds:
# workflow/schemas/config.schema.yaml.
samples: config/samples.tsv
results_dir: results

# --- pack (stage 2) -------------------------------------------------------------------------
# CT series (Sect. 4): aggregates 2-12 mm as rigid clusters of 1 mm spheres, cement matrix
# 0.35-2 mm. Random series (Sect. 8): `ctdem pack --random --diameter-mm D` with D = 74, 100,
# 150, 290 mm; spheres >= 2 mm are aggregates. The paper's literal grading (0.1-0.125 mm 20 %,
# 0.125-2 mm 30 %, 2-12 mm 50 %, shares of the solid area) would need about 15 spheres per mm^2
# (1M spheres at D = 290 mm), while the paper reports 10k-173k (2.3-2.6 per mm^2). Keeping its
# classes and 50 % aggregates, a 0.2 % fine class gives those counts, so that is used here.
pack:
  seed: 0
  matrix_grading:
    - {d_min_mm: 0.35, d_max_mm: 0.5, percent: 9.1}
    - {d_min_mm: 0.5, d_max_mm: 1.0, percent: 30.3}
    - {d_min_mm: 1.0, d_max_mm: 2.0, percent: 60.6}
  cluster_sphere_diameter_mm: 1.0
  mass_rule: union
  density_kg_m3: 2600
  random:
    shape: disc
    aggregate_min_diameter_mm: 2.0
    grading:
      - {d_min_mm: 0.1, d_max_mm: 0.125, percent: 0.2}
      - {d_min_mm: 0.125, d_max_mm: 2.0, percent: 49.8}
      - {d_min_mm: 2.0, d_max_mm: 12.0, percent: 50.0}

# --- specimen (stage 3) ---------------------------------------------------------------------
# CT series: D = 150 mm and 50 mm cut from it, rod loading, CMOD between two 5 x 15 mm areas
# 40 mm apart. D = 150 mm needs a slice of at least 150 x 150 mm (give yours in `sample:`);
# the bundled sample is 50 x 60 mm, so `ctdem cut` refuses 150 mm on it. (The random series uses plates b = D/6 and a 65 mm sphere gauge: run
# `ctdem cut` with a config that sets loading: plates, cmod_kind: spheres.)
specimen:
  diameters_mm: [50, 150]
  loading: rod
  stiffness_factor: 10
  cmod_kind: areas
  cmod_gauge_mm: 40
  cmod_area_mm: [5, 15]

# --- material and dem (stage 4) ---------------------------------------------------------------
# CT series (Sect. 4): matrix E_c 15 GPa, C 140 MPa, T 25 MPa; ITZ 12 / 112 / 20; nu_c 0.2,
# mu 18 deg, alpha_d 0.08, rho 2600; dt 1e-8 s; CMOD control. (Random series, Sect. 8: matrix
# 11 GPa / 140 / 40 MPa, ITZ 8.8 / 112 / 36 MPa.)
material:
  stiffness_rule: pair
  matrix_E_GPa: 15.0
  itz_E_GPa: 12.0
  nu: 0.2
  matrix_T_MPa: 25.0
  matrix_C_MPa: 140.0
  itz_T_MPa: 20.0
  itz_C_MPa: 112.0
  friction_deg: 18.0
  density_kg_m3: 2600.0
dem:
  control: cmod
  cmod_rate_m_s: 0.001
  servo_max_velocity_m_s: 0.01
  damping: 0.08
  dt_s: 1.0e-8
  stop_fraction: 0.3
  stop_cmod_over_d: null          # the paper's rod runs end by P alone
