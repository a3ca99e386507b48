# expect: 3: 'start.support' = 'hook_3' is not allowed
ladder: {n_bars: 4, spacing_m: 0.34}
start: {support: hook_3}
root: {idle: {duration_s: 1.0}}
