# expect: 2: cannot read the value '2001-02-30'
name: 2001-02-30
root: {idle: {duration_s: 1.0}}
