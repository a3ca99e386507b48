# expect: 3: unknown controller 'pid'
include: [../../../trees/lib/brachiation.yaml]
params: {controller: pid, recovery_controller: tvlqr}
ladder: {n_bars: 4, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 1}
root: {forward_brachiation: {controller: $controller, recovery_controller: $recovery_controller}}
