# expect: 4: '$rate' is not a parameter of the mission | did you mean 'rate_rad_s'
params: {rate_rad_s: 0.2}
root:
  settled: {rate_rad_s: $rate}
