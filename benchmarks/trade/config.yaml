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
# A single run is chaotic after its first local failure (a round-off change of dt moves
# sigma_max by several per cent: the setting reference_perturbed measures that floor), so
# every setting runs on five packing seeds of each kind and is judged by its mean error over
# the seeds and the standard error of that mean (ctdem.dem.presets.select_presets).
# Presets are judged on both kinds, the CT discs first (the specimens of the pipeline): a
# preset is the cheapest setting that keeps its promise on both, else on the CT discs, and
# refuses the kind it does not keep it on (ctdem.dem.presets.refused_kind).
preset_criterion_kinds: [ct, random]
# Round-off replicates: one run of a specimen is one draw of its chaotic peak (the noise floor
# above: sd about 7 % per run on CT D45), so the settings that can become presets also run
# count - 1 more times on each specimen, replicate k with dt_safety x (1 + k relative_dt_step)
# (runs/<spec>/<setting>/r<k>/), and the table takes each specimen's mean over its
# replicates: the error of a setting on a specimen is then the mean over its replicates
# against the reference's mean, and its standard error over the seeds shrinks as
# 1 / sqrt(count). The step is negative so no replicate repeats reference_perturbed.
# Only these settings are preset candidates: the others run once per specimen, and the
# cheapest of many single draws within a tolerance would be the luckiest, not the best.
round_off_replicates:
  relative_dt_step: -1.0e-9
  count: {ct: 8, random: 4}
  settings: [reference, default, rate_x0.5, rate_x2, dt_0.95, rate_x4_dt_0.95, rate_x2_dt_0.95]
# More seeds for the preset candidates: the replicates of one specimen are not independent
# draws (at the reference all 8 runs of ct45s0 agree to 0.1 %, and 7 of the 8 of ct45s2 to
# 0.3 % while the eighth takes another crack path, +17 %), so 8 of them shrink the variance of a seed's error only about 3-fold,
# and the setting's error itself varies from seed to seed. Another specimen is an
# independent draw of both for one run's cost: the candidates (round_off_replicates.settings)
# also run once on this many further seeds of each kind (the seeds after the kind's own),
# and their errors and standard errors are taken over all their seeds.
candidate_extra_seeds: {ct: 45, random: 35}
# The converged value: the reference runs at a finite rate too. Its own error against the
# quasi-static limit is extrapolated over these settings, which differ from the base only
# in the loading rate (ctdem.dem.rate_limit: sigma_0 (1 + b (v / v_ref)^p), p >= 1), and
# every preset is judged against that limit (ctdem.dem.presets.select_presets).
rate_ladder: [rate_x0.5, default, rate_x2, rate_x4, rate_x8]
# One knob changed per setting (plus combinations for the fast end). Knob names follow
# DESIGN.md "Numerical knobs" (mass scaling: dem.mass_scaling, density x f, critical step x
# sqrt f: bit-identical to the rate x sqrt f). Settings with a variant repack the specimen
# (d_min, graded resolution: pack.graded) and are not dem presets.
settings:
  reference: {knob: reference, value: 0, dem: {velocity_m_s: 0.0125, dt_safety: 0.5}}
  reference_perturbed: {knob: noise_floor, value: 1.0e-9, selectable: false,
                        dem: {velocity_m_s: 0.0125, dt_safety: 0.5000000005}}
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
  # added 2026-12-25 (third session): rate_x2, the fast preset, is 11.7x cheaper than the
  # reference in particle-steps but 9.7-9.8x in wall time one run at a time (preset_wall.py:
  # a run's fixed costs and its neighbour-list rebuilds, which follow the displacement, not
  # the steps); the larger step buys the margin
  rate_x2_dt_0.95: {knob: combination, value: 0, dem: {velocity_m_s: 0.1, dt_safety: 0.95}}
  rate_x8_dt_0.95: {knob: combination, value: 0, dem: {velocity_m_s: 0.4, dt_safety: 0.95}}
  mass_x4: {knob: mass_scaling, value: 4, dem: {mass_scaling: 4.0}}
  mass_x16: {knob: mass_scaling, value: 16, dem: {mass_scaling: 16.0}}
  dmin_0.5: {knob: d_min, value: 0.5, dem: {}, variant: dmin_0.5}
  dmin_0.7: {knob: d_min, value: 0.7, dem: {}, variant: dmin_0.7}
  # Knobs that change no particle-step (cost ranked by wall time only): the neighbour-list
  # skin (a rebuild when a particle has moved half of it) and the time series' interval.
  skin_0.1: {knob: neighbour_list, value: 0.1, dem: {skin_factor: 0.1}}
  skin_0.4: {knob: neighbour_list, value: 0.4, dem: {skin_factor: 0.4}}
  output_x5: {knob: output_interval, value: 1000, dem: {output_every_steps: 1000}}
  graded: {knob: graded_resolution, value: 0, dem: {}, variant: graded}
  graded_rate_x4: {knob: combination, value: 0, dem: {velocity_m_s: 0.2}, variant: graded}
  # CMOD control (the pipeline's default loading), judged against the same reference: a
  # quasi-static peak does not depend on which displacement the servo holds.
  cmod_default: {knob: cmod_rate, value: 0.002, dem: {control: cmod, cmod_rate_m_s: 0.002}}
  cmod_rate_x0.5: {knob: cmod_rate, value: 0.001, dem: {control: cmod, cmod_rate_m_s: 0.001}}
  cmod_rate_x2: {knob: cmod_rate, value: 0.004, dem: {control: cmod, cmod_rate_m_s: 0.004}}
  cmod_rate_x4: {knob: cmod_rate, value: 0.008, dem: {control: cmod, cmod_rate_m_s: 0.008}}
  cmod_dt_0.95: {knob: combination, value: 0,
                 dem: {control: cmod, cmod_rate_m_s: 0.002, dt_safety: 0.95}}
# Specimens: discs of the sample's CT slice (packed from results/mortar/phases.h5 with the
# default config's matrix grading, d_min 0.35 mm; the seed moves the mortar spheres, the
# aggregates stay where the image has them) and random discs, five seeds each. Graded
# resolution: the variant's grading only in a central band along the loading axis, outside
# it the classes below outside_d_min_mm dropped (pack.graded).
phases: results/mortar/phases.h5
ct:
  diameter_mm: 45
  seeds: [0, 1, 2, 3, 4]
  variants:
    default:
      grading: &ct_default
        - {d_min_mm: 0.35, d_max_mm: 0.5, percent: 9.1}
        - {d_min_mm: 0.5, d_max_mm: 1.0, percent: 30.3}
        - {d_min_mm: 1.0, d_max_mm: 2.0, percent: 60.6}
    dmin_0.5:
      grading:
        - {d_min_mm: 0.5, d_max_mm: 1.0, percent: 39.4}
        - {d_min_mm: 1.0, d_max_mm: 2.0, percent: 60.6}
    dmin_0.7:
      grading:
        - {d_min_mm: 0.7, d_max_mm: 1.0, percent: 39.4}
        - {d_min_mm: 1.0, d_max_mm: 2.0, percent: 60.6}
    graded:
      grading: *ct_default
      graded: {band_width_mm: 10.0, outside_d_min_mm: 0.7}
random:
  diameter_mm: 74
  seeds: [0, 1, 2, 3, 4]
  variants:
    default:
      grading: &rnd_default
        - {d_min_mm: 0.4, d_max_mm: 1.6, percent: 55.0}
        - {d_min_mm: 2.0, d_max_mm: 8.0, percent: 45.0}
    dmin_0.5:
      grading:
        - {d_min_mm: 0.5, d_max_mm: 1.6, percent: 55.0}
        - {d_min_mm: 2.0, d_max_mm: 8.0, percent: 45.0}
    dmin_0.7:
      grading:
        - {d_min_mm: 0.7, d_max_mm: 1.6, percent: 55.0}
        - {d_min_mm: 2.0, d_max_mm: 8.0, percent: 45.0}
    graded:
      grading: *rnd_default
      graded: {band_width_mm: 10.0, outside_d_min_mm: 0.8}
