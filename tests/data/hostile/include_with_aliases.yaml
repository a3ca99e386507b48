# expect: lib/aliases.yaml:3: anchors and aliases
include: [lib/aliases.yaml]
root: {idle: {duration_s: 1.0}}
