# expect: 3: start at B on bar 9 needs bar 9
ladder: {n_bars: 4, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 9}
root: {idle: {duration_s: 1.0}}
