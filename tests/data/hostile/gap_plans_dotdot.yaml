# expect: 3: is outside the folders
ladder: {n_bars: 4, spacing_m: 0.34}
root: {swing: {behavior: BF, gap_plans: ../../../../../../../../../etc}}
