# expect: 3: 'hold_s' = -0.1
ladder: {n_bars: 4, spacing_m: 0.34}
root: {swing: {behavior: BF, hold_s: -0.1}}
