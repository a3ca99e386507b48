# expect: 2: 'spacing_m' = .inf is not a finite number
ladder: {n_bars: 4, spacing_m: .inf}
root: {idle: {duration_s: 1.0}}
