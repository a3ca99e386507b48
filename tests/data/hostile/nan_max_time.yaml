# expect: 2: 'max_time_s' = .nan is not a finite number
max_time_s: .nan
root: {idle: {duration_s: 1.0}}
