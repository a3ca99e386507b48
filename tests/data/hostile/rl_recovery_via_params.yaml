# expect: 5: controller 'rl' cannot fly a ZF swing
include: [../../../trees/lib/brachiation.yaml]
params:
  controller: pd
  recovery_controller: rl
ladder: {n_bars: 4, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 1}
root: {forward_brachiation: {controller: $controller, recovery_controller: $recovery_controller}}
