# written by benchmarks/trade (select_presets); do not edit by hand
source: benchmarks/trade/trade.csv
table_sha256: 6f13b2e0f9c170ba12c7f3e39297848ff8c048448e42cacecd1aacdb7029e675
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
      wall_s_mean: 23.91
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
    setting: default
    dem:
      control: velocity
      damping: 0.08
      dt_safety: 0.8
      mass_scaling: 1.0
      velocity_m_s: 0.05
    refuses:
    - random
    measured:
      speedup_vs_reference: 5.987
      err_bound_sigma_max: 0.02703
      mean_err_sigma_max: -0.00578
      se_err_sigma_max: 0.02125
      max_err_sigma_max: 0.07775
      wall_s_mean: 4.48
      specimens: 10
      kinds:
        ct:
          met: true
          err_bound: 0.02703
          mean: -0.00578
          se: 0.02125
          speedup: 6.14022
          n: 5
        random:
          met: false
          err_bound: 0.04278
          mean: 0.0271
          se: 0.01568
          speedup: 5.83432
          n: 5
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
      speedup_vs_reference: 11.101
      err_bound_sigma_max: 0.09786
      mean_err_sigma_max: 0.06417
      se_err_sigma_max: 0.03368
      max_err_sigma_max: 0.14769
      wall_s_mean: 2.85
      specimens: 10
      kinds:
        ct:
          met: true
          err_bound: 0.04272
          mean: -0.01245
          se: 0.03028
          speedup: 11.41513
          n: 5
        random:
          met: true
          err_bound: 0.09786
          mean: 0.06417
          se: 0.03368
          speedup: 10.78641
          n: 5
