# expect: 3: 'start.x.3' = 50
ladder: {n_bars: 4, spacing_m: 0.34}
start: {x: [0.5, -0.5, 0, 50]}
root: {idle: {duration_s: 1.0}}
