# expect: 3: gap_plans folder
ladder: {n_bars: 4, spacing_m: 0.34}
root: {swing: {behavior: BF, gap_plans: no_such_folder_anywhere}}
