# expect: 3: 'start.x.1' = 'a' is not a number
ladder: {n_bars: 4, spacing_m: 0.34}
start: {x: [0, a, 0, 0]}
root: {idle: {duration_s: 1.0}}
