# expect: 2: YAML tag 'tag:yaml.org,2002:python/name:os.system'
root: !!python/name:os.system
