# expect: 2: YAML tag 'tag:yaml.org,2002:python/object/apply:os.system'
!!python/object/apply:os.system [echo pwned]
