# expect: 3: controller 'rl' cannot fly a ZF swing
ladder: {n_bars: 4, spacing_m: 0.34}
root: {swing: {behavior: ZF, controller: rl}}
