# expect: 2: 'ladder.n_bars' = 1000000
ladder: {n_bars: 1000000}
root: {idle: {duration_s: 1.0}}
