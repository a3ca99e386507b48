# expect: 3: 'start.support_bar' = -1
ladder: {n_bars: 4, spacing_m: 0.34}
start: {support_bar: -1}
root: {idle: {duration_s: 1.0}}
