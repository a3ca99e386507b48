# expect: 3: 'x' = .nan is not a finite number
ladder: {n_bars: 4, spacing_m: 0.34}
start: {x: [0.1, .nan, 0.0, 0.0], support_bar: 1}
root: {idle: {duration_s: 1.0}}
