# expect: 2: 'rate_rad_s' = 0
root: {settled: {rate_rad_s: 0}}
