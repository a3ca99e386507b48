# expect: 2: anchors and aliases (&name, *name) are not allowed
max_time_s: &t 10
root: {idle: {duration_s: 1.0}}
