# expect: 4: a joint angle of 1e+06 rad
ladder: {n_bars: 4, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 1}
root: {swing: {behavior: BF, plan: hook_1, trajectory: 'plans/huge_state.{support}.csv'}}
