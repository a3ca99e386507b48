# expect: 1: not a mapping
- idle: {duration_s: 1}
