# expect: 2: 'params.x' = [1, 2]
params: {x: [1, 2]}
root: {idle: {duration_s: 1.0}}
