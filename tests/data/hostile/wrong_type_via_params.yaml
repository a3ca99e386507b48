# expect: 2: 'duration_s' = 'soon' is not a number
params: {wait: soon}
root: {idle: {duration_s: $wait}}
