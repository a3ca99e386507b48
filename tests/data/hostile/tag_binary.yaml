# expect: 2: YAML tag 'tag:yaml.org,2002:binary'
name: !!binary aGVsbG8=
root: {idle: {duration_s: 1.0}}
