# written by benchmarks/trade (select_presets); do not edit by hand
source: benchmarks/trade/trade.csv
table_sha256: 2b27e3853ba71bed732285d537824eb0f08609ea47bb8063542c3ccb12ee9e0d
criteria:
  accurate: '|mean error sigma_max| + s.e. <= 1%, quasi-static'
  balanced: '|mean error sigma_max| + s.e. <= 3%, >= 3x cheaper than accurate, quasi-static'
  fast: '|mean error sigma_max| + s.e. <= 10%, >= 10x cheaper than accurate'
fast_meets_tenth: true
reference_bias_sigma_max:
  ct:
    settings:
    - rate_x0.5
    - default
    - rate_x2
    - rate_x4
    - rate_x8
    bias: 0.00022
    se: 0.00129
    bias_p95: 0.00387
    p: 1.87
    chi2: 0.7599
    dof: 3
    linear_bias: 0.00301
    linear_se: 0.00141
    linear_chi2: 2.93205
    points: 5
    seeds: 50
  random:
    settings:
    - rate_x0.5
    - default
    - rate_x2
    - rate_x4
    - rate_x8
    bias: 0.00154
    se: 0.00135
    bias_p95: 0.00432
    p: 1.614
    chi2: 1.55315
    dof: 3
    linear_bias: 0.00949
    linear_se: 0.00112
    linear_chi2: 16.18713
    points: 5
    seeds: 40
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
      err_bound_sigma_max: 0.00289
      mean_err_sigma_max: 0.00154
      se_err_sigma_max: 0.00135
      max_err_sigma_max: 0.0
      wall_s_mean: 25.49
      specimens: 90
      kinds:
        ct:
          met: true
          err_bound: 0.00151
          mean: 0.00022
          se: 0.00129
          speedup: 1.0
          n: 50
        random:
          met: true
          err_bound: 0.00289
          mean: 0.00154
          se: 0.00135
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
      err_bound_sigma_max: 0.02857
      mean_err_sigma_max: 0.01822
      se_err_sigma_max: 0.01034
      max_err_sigma_max: 0.24262
      wall_s_mean: 3.9
      specimens: 90
      kinds:
        ct:
          met: true
          err_bound: 0.01694
          mean: -0.00649
          se: 0.01045
          speedup: 7.56355
          n: 50
        random:
          met: true
          err_bound: 0.02857
          mean: 0.01822
          se: 0.01034
          speedup: 7.06553
          n: 40
  fast:
    setting: rate_x2_dt_0.95
    dem:
      control: velocity
      damping: 0.08
      dt_safety: 0.95
      mass_scaling: 1.0
      velocity_m_s: 0.1
    refuses: []
    measured:
      speedup_vs_reference: 13.939
      err_bound_sigma_max: 0.04934
      mean_err_sigma_max: 0.03452
      se_err_sigma_max: 0.01482
      max_err_sigma_max: 0.31691
      wall_s_mean: 1.74
      specimens: 90
      kinds:
        ct:
          met: true
          err_bound: 0.02171
          mean: -0.00832
          se: 0.01339
          speedup: 14.38909
          n: 50
        random:
          met: true
          err_bound: 0.04934
          mean: 0.03452
          se: 0.01482
          speedup: 13.37548
          n: 40
