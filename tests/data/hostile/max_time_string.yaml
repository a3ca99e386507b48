# expect: 2: 'max_time_s' = '60' is not a number
max_time_s: '60'
root: {idle: {duration_s: 1.0}}
