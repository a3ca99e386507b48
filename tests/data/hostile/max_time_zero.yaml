# expect: 2: 'max_time_s' = 0
max_time_s: 0
root: {idle: {duration_s: 1.0}}
