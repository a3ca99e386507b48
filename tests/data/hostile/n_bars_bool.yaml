# expect: 2: 'ladder.n_bars' = True is not an integer
ladder: {n_bars: true}
root: {idle: {duration_s: 1.0}}
