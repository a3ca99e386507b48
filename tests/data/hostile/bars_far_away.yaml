# expect: 2: 'ladder.bars_m.1' = 1e+20
ladder: {bars_m: [0.0, 1.0e+20]}
root: {idle: {duration_s: 1.0}}
