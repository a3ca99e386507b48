# expect: lib/tagged.yaml:3: YAML tag 'tag:yaml.org,2002:python/object/apply:os.system'
include: [lib/tagged.yaml]
root: {idle: {duration_s: 1.0}}
