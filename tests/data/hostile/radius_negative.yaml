# expect: 2: 'ladder.radius_m' = -0.01
ladder: {n_bars: 4, radius_m: -0.01}
root: {idle: {duration_s: 1.0}}
