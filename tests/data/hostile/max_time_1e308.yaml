# expect: 2: 'max_time_s' = 1e+308
max_time_s: 1.0e+308
root: {idle: {duration_s: 1.0}}
