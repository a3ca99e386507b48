# expect: 3: invalid YAML
root: {idle: {duration_s: 1}
