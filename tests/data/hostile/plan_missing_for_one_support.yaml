# expect: 4: only_hook_1.hook_2.csv' does not exist
ladder: {n_bars: 4, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 1}
root: {swing: {behavior: BF, trajectory: 'plans/only_hook_1.{support}.csv'}}
