# expect: 2: 'ladder.spacing_m' = 0
ladder: {n_bars: 4, spacing_m: 0}
root: {idle: {duration_s: 1.0}}
