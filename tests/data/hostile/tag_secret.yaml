# expect: 2: YAML tag '!secret' is not allowed
name: !secret hunter2
root: {idle: {duration_s: 1.0}}
