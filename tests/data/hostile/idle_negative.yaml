# expect: 2: 'duration_s' = -1
root: {idle: {duration_s: -1}}
