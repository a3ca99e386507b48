# expect: 3: invalid YAML
na me: x
root: {idle: {duration_s: 1.0}}
