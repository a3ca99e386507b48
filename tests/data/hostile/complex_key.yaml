# expect: 2: key ['a', 'b'] is not a string
? [a, b]
: 1
root: {idle: {duration_s: 1.0}}
