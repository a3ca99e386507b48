# expect: 5: controller 'rl' cannot fly a FB swing
include: [../../../trees/lib/brachiation.yaml]
ladder: {n_bars: 4, spacing_m: 0.34}
start: {fixed_point: F, support_bar: 1}
root: {backward_brachiation: {controller: rl}}
