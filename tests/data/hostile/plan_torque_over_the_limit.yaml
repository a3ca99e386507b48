# expect: 4: its torque peaks at 5 N m, beyond the mission's motor limit of 3.5 N m
ladder: {n_bars: 4, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 1}
root: {swing: {behavior: BF, plan: hook_1, trajectory: 'plans/over_torque.{support}.csv'}}
