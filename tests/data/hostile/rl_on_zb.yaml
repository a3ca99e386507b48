# expect: 3: controller 'rl' cannot fly a ZB swing
ladder: {n_bars: 4, spacing_m: 0.34}
root: {swing: {behavior: ZB, controller: rl}}
