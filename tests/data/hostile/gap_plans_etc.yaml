# expect: 3: gap_plans folder '/etc' is outside
ladder: {n_bars: 4, spacing_m: 0.34}
root: {swing: {behavior: BF, gap_plans: /etc}}
