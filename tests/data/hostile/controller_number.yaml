# expect: 3: 'controller' = 5 is not a string
ladder: {n_bars: 4, spacing_m: 0.34}
root: {swing: {behavior: BF, controller: 5}}
