# written by benchmarks/trade (select_presets); do not edit by hand
source: benchmarks/trade/trade.csv
table_sha256: 7b83057c99a0112d68a6c13b621a1a23741aea0a25a53e09627964dfead1be0e
criteria:
  accurate: max |error sigma_max| <= 1%, cheapest, quasi-static
  balanced: max |error sigma_max| <= 3%, cheapest, quasi-static
  fast: max |error sigma_max| <= 10%, cheapest
fast_meets_tenth: false
presets:
  accurate:
    setting: default
    dem:
      control: velocity
      damping: 0.08
      dt_safety: 0.8
      mass_scaling: 1.0
      velocity_m_s: 0.05
    measured:
      speedup_vs_reference: 6.107
      max_err_sigma_max: 0.00013
      wall_s_mean: 44.88
      specimens: 1
  balanced:
    setting: rate_x4
    dem:
      control: velocity
      damping: 0.08
      dt_safety: 0.8
      mass_scaling: 1.0
      velocity_m_s: 0.2
    measured:
      speedup_vs_reference: 21.209
      max_err_sigma_max: 0.01611
      wall_s_mean: 11.08
      specimens: 1
  fast:
    setting: rate_x8_dt_0.95
    dem:
      control: velocity
      damping: 0.08
      dt_safety: 0.95
      mass_scaling: 1.0
      velocity_m_s: 0.4
    measured:
      speedup_vs_reference: 41.303
      max_err_sigma_max: 0.02231
      wall_s_mean: 23.68
      specimens: 1
