# expect: 2: 'bars_m' = .nan is not a finite number
ladder: {bars_m: [0.0, .nan, 0.68]}
root: {idle: {duration_s: 1.0}}
