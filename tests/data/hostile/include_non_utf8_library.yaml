# expect: lib/latin1.yaml:2: not UTF-8 text
include: [lib/latin1.yaml]
root: {idle: {duration_s: 1.0}}
