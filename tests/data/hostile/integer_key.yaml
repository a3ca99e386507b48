# expect: 2: key 1 is not a string
1: one
root: {idle: {duration_s: 1.0}}
