# expect: 2: 'radius_m' = .NaN is not a finite number
ladder: {n_bars: 4, radius_m: .NaN}
root: {idle: {duration_s: 1.0}}
