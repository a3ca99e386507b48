# expect: 2: 'include' = 'lib/strong_catch.yaml' is not a list
include: lib/strong_catch.yaml
root: {idle: {duration_s: 1.0}}
