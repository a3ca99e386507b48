# expect: 2: YAML tag 'tag:yaml.org,2002:map'
root: !!map {idle: {duration_s: 1}}
