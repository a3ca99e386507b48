# expect: 2: 'duration_s' = True is not a number
root: {idle: {duration_s: true}}
