# expect: 2: 'ladder.n_bars' = 3723
ladder: {n_bars: 1:02:03}
root: {idle: {duration_s: 1.0}}
