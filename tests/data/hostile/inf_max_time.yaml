# expect: 2: 'max_time_s' = .inf
max_time_s: .inf
root: {idle: {duration_s: 1.0}}
