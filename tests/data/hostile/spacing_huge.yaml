# expect: 2: 'ladder.spacing_m' = 5
ladder: {n_bars: 4, spacing_m: 5}
root: {idle: {duration_s: 1.0}}
