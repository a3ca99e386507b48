# expect: 2: YAML tag '!' is not allowed
name: ! plain
root: {idle: {duration_s: 1.0}}
