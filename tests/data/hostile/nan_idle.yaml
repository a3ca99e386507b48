# expect: 2: 'duration_s' = -.inf
root: {idle: {duration_s: -.inf}}
