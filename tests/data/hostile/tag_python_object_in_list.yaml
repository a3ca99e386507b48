# expect: 4: YAML tag 'tag:yaml.org,2002:python/object:os._wrap_close'
root:
  sequence: {memory: true, children: [
    !!python/object:os._wrap_close {}]}
