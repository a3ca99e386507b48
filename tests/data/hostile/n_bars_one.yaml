# expect: 2: 'ladder.n_bars' = 1
ladder: {n_bars: 1}
root: {idle: {duration_s: 1.0}}
