# written by benchmarks/trade (select_presets); do not edit by hand
source: benchmarks/trade/trade.csv
table_sha256: fc6eff82d3beb973e9fe308d71e8ad5b27549fc920600fbd24c73c20a489d305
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
      wall_s_mean: 37.02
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
      speedup_vs_reference: 24.524
      err_bound_sigma_max: 0.0918
      mean_err_sigma_max: 0.04747
      se_err_sigma_max: 0.04433
      max_err_sigma_max: 0.23011
      wall_s_mean: 2.51
      specimens: 10
      kinds:
        ct:
          met: true
          err_bound: 0.0918
          mean: 0.04747
          se: 0.04433
          speedup: 24.22557
          n: 5
        random:
          met: false
          err_bound: 0.18624
          mean: 0.16017
          se: 0.02608
          speedup: 24.82183
          n: 5
