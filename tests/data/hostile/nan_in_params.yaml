# expect: 2: 'pause_s' = .nan is not a finite number
params: {pause_s: .nan}
root: {idle: {duration_s: $pause_s}}
