# expect: 3: contains NaN or inf
ladder: {bars_m: [0.0, 0.34, 0.68]}
root: {swing: {behavior: BF, plan: hook_1, gap_plans: ../tests/data/hostile/gap_plans}}
