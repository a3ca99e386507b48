# expect: 2: key None is not a string
~: nothing
root: {idle: {duration_s: 1.0}}
