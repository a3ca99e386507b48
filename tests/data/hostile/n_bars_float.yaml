# expect: 2: 'ladder.n_bars' = 6.0 is not an integer
ladder: {n_bars: 6.0, spacing_m: 0.34}
root: {idle: {duration_s: 1.0}}
