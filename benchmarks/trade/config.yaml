# The speed/accuracy trade study (issue 6): `snakemake -s benchmarks/trade/Snakefile -j2`
# from the repository root. Every setting runs on every specimen; errors are against the
# reference setting of the same specimen (same packing).
#
# Base numerics of every run: velocity control at 0.05 m/s (the test suite's rate), the same
# on both kinds of disc. (A first try under the default CMOD control, on a D25 cut of an
# older results/mortar/assembly.h5, never loaded: the top rod moved 0.3 mm with P = 0.)
base_dem:
  control: velocity
  velocity_m_s: 0.05
  damping: 0.08
  dt_safety: 0.8
  mass_scaling: 1.0
  output_every_steps: 200
  progress_every_steps: 100000
  checkpoint_every_steps: 100000000
  max_steps: 5000000
reference: reference
# Presets are chosen on the CT disc: on the random D40 discs sigma_max moves by 5-22 % when
# only dt_safety changes (0.8 -> 0.5), the reference run included, i.e. the crack path there
# is sensitive to any perturbation and three seeds cannot resolve 1 %; their errors are in
# the table beside the CT ones (BENCHMARKS.md "trade").
preset_criterion_kinds: [ct]
# One knob changed per setting (plus two combinations for the fast end). Knob names follow
# DESIGN.md "Numerical knobs" (mass scaling: dem.mass_scaling, density x f, critical step x
# sqrt f). Graded resolution: the pack stage has no central fine band - not measured.
settings:
  reference: {knob: reference, value: 0, dem: {velocity_m_s: 0.0125, dt_safety: 0.5}}
  default: {knob: default, value: 0, dem: {}}
  rate_x0.5: {knob: loading_rate, value: 0.025, dem: {velocity_m_s: 0.025}}
  rate_x2: {knob: loading_rate, value: 0.1, dem: {velocity_m_s: 0.1}}
  rate_x4: {knob: loading_rate, value: 0.2, dem: {velocity_m_s: 0.2}}
  rate_x8: {knob: loading_rate, value: 0.4, dem: {velocity_m_s: 0.4}}
  dt_0.5: {knob: dt_safety, value: 0.5, dem: {dt_safety: 0.5}}
  dt_0.95: {knob: dt_safety, value: 0.95, dem: {dt_safety: 0.95}}
  damp_0.02: {knob: damping, value: 0.02, dem: {damping: 0.02}}
  damp_0.3: {knob: damping, value: 0.3, dem: {damping: 0.3}}
  rate_x4_dt_0.95: {knob: combination, value: 0, dem: {velocity_m_s: 0.2, dt_safety: 0.95}}
  rate_x8_dt_0.95: {knob: combination, value: 0, dem: {velocity_m_s: 0.4, dt_safety: 0.95}}
  mass_x4: {knob: mass_scaling, value: 4, dem: {mass_scaling: 4.0}}
  mass_x16: {knob: mass_scaling, value: 16, dem: {mass_scaling: 16.0}}
  mass_x100: {knob: mass_scaling, value: 100, dem: {mass_scaling: 100.0}}
  dmin_0.5: {knob: d_min, value: 0.5, dem: {}, variant: dmin_0.5}
  dmin_0.7: {knob: d_min, value: 0.7, dem: {}, variant: dmin_0.7}
# Specimens: the sample's D25 CT disc (packed from results/mortar/phases.h5 with the default
# config's matrix grading, d_min 0.35 mm) and a random 40 mm disc, three seeds.
phases: results/mortar/phases.h5
ct:
  diameter_mm: 25
  variants:
    default:
      - {d_min_mm: 0.35, d_max_mm: 0.5, percent: 9.1}
      - {d_min_mm: 0.5, d_max_mm: 1.0, percent: 30.3}
      - {d_min_mm: 1.0, d_max_mm: 2.0, percent: 60.6}
    dmin_0.5:
      - {d_min_mm: 0.5, d_max_mm: 1.0, percent: 39.4}
      - {d_min_mm: 1.0, d_max_mm: 2.0, percent: 60.6}
    dmin_0.7:
      - {d_min_mm: 0.7, d_max_mm: 1.0, percent: 39.4}
      - {d_min_mm: 1.0, d_max_mm: 2.0, percent: 60.6}
random:
  diameter_mm: 40
  seeds: [0, 1, 2]
  variants:
    default:
      - {d_min_mm: 0.4, d_max_mm: 1.6, percent: 55.0}
      - {d_min_mm: 2.0, d_max_mm: 8.0, percent: 45.0}
    dmin_0.5:
      - {d_min_mm: 0.5, d_max_mm: 1.6, percent: 55.0}
      - {d_min_mm: 2.0, d_max_mm: 8.0, percent: 45.0}
    dmin_0.7:
      - {d_min_mm: 0.7, d_max_mm: 1.6, percent: 55.0}
      - {d_min_mm: 2.0, d_max_mm: 8.0, percent: 45.0}
