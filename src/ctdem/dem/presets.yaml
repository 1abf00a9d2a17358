# written by benchmarks/trade (select_presets); do not edit by hand
source: benchmarks/trade/trade.csv
table_sha256: 80ef5394b848bc82dccb3e74f905cb4af7f1f29437bba6af3b0d15f59e30a0c9
criteria:
  accurate: '|mean error sigma_max| + s.e. <= 1%, quasi-static'
  balanced: '|mean error sigma_max| + s.e. <= 3%, >= 3x cheaper than accurate, quasi-static'
  fast: '|mean error sigma_max| + s.e. <= 10%, >= 10x cheaper than accurate'
fast_meets_tenth: false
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
      wall_s_mean: 26.61
      specimens: 10
      kinds:
        ct:
          met: true
          err_bound: 0.0
          mean: 0.0
          se: 0.0
          speedup: 1.0
          n: 5
        random:
          met: true
          err_bound: 0.0
          mean: 0.0
          se: 0.0
          speedup: 1.0
          n: 5
  balanced:
    setting: null
    dem: {}
    refuses:
    - all
  fast:
    setting: rate_x4_dt_0.95
    dem:
      control: velocity
      damping: 0.08
      dt_safety: 0.95
      mass_scaling: 1.0
      velocity_m_s: 0.2
    refuses:
    - random
    measured:
      speedup_vs_reference: 23.492
      err_bound_sigma_max: 0.0918
      mean_err_sigma_max: 0.04747
      se_err_sigma_max: 0.04433
      max_err_sigma_max: 0.23011
      wall_s_mean: 1.68
      specimens: 10
      kinds:
        ct:
          met: true
          err_bound: 0.0918
          mean: 0.04747
          se: 0.04433
          speedup: 23.76971
          n: 5
        random:
          met: false
          err_bound: 0.18624
          mean: 0.16017
          se: 0.02608
          speedup: 23.21495
          n: 5
