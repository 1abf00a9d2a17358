# written by benchmarks/trade (select_presets); do not edit by hand
source: benchmarks/trade/trade.csv
table_sha256: e1ae17ec6cba02a0888628323daeb85b620a7f3b381e33119fcbe731a3660aaf
criteria:
  accurate: '|mean error sigma_max| + standard error <= 1% on every specimen kind,
    cheapest, quasi-static'
  balanced: '|mean error sigma_max| + standard error <= 3% on every specimen kind,
    cheapest, quasi-static'
  fast: '|mean error sigma_max| + standard error <= 10% on every specimen kind, cheapest'
fast_meets_tenth: true
presets:
  accurate:
    setting: reference
    dem:
      control: velocity
      damping: 0.08
      dt_safety: 0.5
      mass_scaling: 1.0
      velocity_m_s: 0.0125
    measured:
      speedup_vs_reference: 1.0
      err_bound_sigma_max: 0.0
      mean_err_sigma_max: 0.0
      se_err_sigma_max: 0.0
      max_err_sigma_max: 0.0
      wall_s_mean: 27.82
      specimens: 5
  balanced:
    setting: default
    dem:
      control: velocity
      damping: 0.08
      dt_safety: 0.8
      mass_scaling: 1.0
      velocity_m_s: 0.05
    measured:
      speedup_vs_reference: 5.455
      err_bound_sigma_max: 0.02606
      mean_err_sigma_max: 0.01538
      se_err_sigma_max: 0.01068
      max_err_sigma_max: 0.0391
      wall_s_mean: 5.42
      specimens: 5
  fast:
    setting: rate_x8_dt_0.95
    dem:
      control: velocity
      damping: 0.08
      dt_safety: 0.95
      mass_scaling: 1.0
      velocity_m_s: 0.4
    measured:
      speedup_vs_reference: 19.616
      err_bound_sigma_max: 0.07454
      mean_err_sigma_max: 0.05691
      se_err_sigma_max: 0.01763
      max_err_sigma_max: 0.09738
      wall_s_mean: 1.63
      specimens: 5
