# expect: 2: 'duration_s' = '1.0' is not a number
root: {idle: {duration_s: '1.0'}}
