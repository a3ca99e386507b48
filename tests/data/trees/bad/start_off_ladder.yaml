# expect: 3: start at B on bar 0 needs bar -1
ladder: {n_bars: 4, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 0}
root:
  idle: {duration_s: 1}
