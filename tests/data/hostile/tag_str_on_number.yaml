# expect: 3: YAML tag 'tag:yaml.org,2002:float'
root:
  idle: {duration_s: !!float 1}
