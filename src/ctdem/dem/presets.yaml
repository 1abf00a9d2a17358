# written by benchmarks/trade (select_presets); do not edit by hand
source: benchmarks/trade/trade.csv
table_sha256: 88b90952fc76ed4ef74bd3013dddfeefa0dac5ff23decb51ef7c6cec59b9b881
criteria:
  accurate: '|mean error sigma_max| + s.e. <= 1%, quasi-static'
  balanced: '|mean error sigma_max| + s.e. <= 3%, >= 3x cheaper than accurate, quasi-static'
  fast: '|mean error sigma_max| + s.e. <= 10%, >= 10x cheaper than accurate'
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
    refuses: []
    measured:
      speedup_vs_reference: 1.0
      err_bound_sigma_max: 0.0
      mean_err_sigma_max: 0.0
      se_err_sigma_max: 0.0
      max_err_sigma_max: 0.0
      wall_s_mean: 25.49
      specimens: 90
      kinds:
        ct:
          met: true
          err_bound: 0.0
          mean: 0.0
          se: 0.0
          speedup: 1.0
          n: 50
        random:
          met: true
          err_bound: 0.0
          mean: 0.0
          se: 0.0
          speedup: 1.0
          n: 40
  balanced:
    setting: dt_0.95
    dem:
      control: velocity
      damping: 0.08
      dt_safety: 0.95
      mass_scaling: 1.0
      velocity_m_s: 0.05
    refuses: []
    measured:
      speedup_vs_reference: 7.342
      err_bound_sigma_max: 0.02691
      mean_err_sigma_max: 0.01666
      se_err_sigma_max: 0.01025
      max_err_sigma_max: 0.24262
      wall_s_mean: 3.9
      specimens: 90
      kinds:
        ct:
          met: true
          err_bound: 0.01708
          mean: -0.00671
          se: 0.01037
          speedup: 7.56355
          n: 50
        random:
          met: true
          err_bound: 0.02691
          mean: 0.01666
          se: 0.01025
          speedup: 7.06553
          n: 40
  fast:
    setting: rate_x2
    dem:
      control: velocity
      damping: 0.08
      dt_safety: 0.8
      mass_scaling: 1.0
      velocity_m_s: 0.1
    refuses: []
    measured:
      speedup_vs_reference: 11.647
      err_bound_sigma_max: 0.05075
      mean_err_sigma_max: 0.04055
      se_err_sigma_max: 0.0102
      max_err_sigma_max: 0.27636
      wall_s_mean: 2.9
      specimens: 90
      kinds:
        ct:
          met: true
          err_bound: 0.02006
          mean: 0.00749
          se: 0.01256
          speedup: 12.04375
          n: 50
        random:
          met: true
          err_bound: 0.05075
          mean: 0.04055
          se: 0.0102
          speedup: 11.15209
          n: 40
