# expect: 4: is outside the folders a mission may read
ladder: {n_bars: 4, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 1}
root: {swing: {behavior: BF, plan: hook_1, trajectory: '../../../../../../../../etc/shadow'}}
