# expect: 3: 'start.support_bar' = True is not an integer
ladder: {n_bars: 4, spacing_m: 0.34}
start: {fixed_point: B, support_bar: true}
root: {idle: {duration_s: 1.0}}
