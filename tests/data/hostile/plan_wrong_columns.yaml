# expect: 4: missing column(s) u_nm
ladder: {n_bars: 4, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 1}
root: {swing: {behavior: BF, plan: hook_1, trajectory: 'plans/wrong_columns.{support}.csv'}}
