# expect: 2: 'max_time_s' = 1.0e+999 is not a finite number
max_time_s: 1.0e+999
root: {idle: {duration_s: 1.0}}
