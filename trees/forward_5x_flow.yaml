# Five forward brachiations that flow (issue 20): each landing's contact starts the next
# release, no FC, no pause, no separate catch (trees/lib/brachiation.yaml,
# forward_brachiation_flow; docs/trees.md, "The flowing gait"). Bars 0.34 m apart, the
# robot starts in B (hook_2 on bar 0, hook_1 supporting on bar 1) as forward_5x does.
# The mission ends in B with both hooks seated, checked from the estimate (end_seated): no
# push after the last touch (FC's 1.5 N m re-seat held the new hook on its bar outside the
# groove in pd seed 7, and in 13 of 120 bench trials on the 4.4 s plans).
version: 1
name: forward_5x_flow
description: Five flowing forward brachiations, support bar 1 -> 6, with recovery.
include: [lib/brachiation.yaml]
params: {controller: pd, recovery_controller: tvlqr, impact_torque_nm: 2.5, impact_min_s: 0.02}
ladder: {n_bars: 7, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 1, support: hook_1}
max_time_s: 240
root:
  sequence:
    name: forward 5x flow
    memory: true
    children:
      - repeat:
          num_success: 5
          child:
            forward_brachiation_flow:
              controller: $controller
              recovery_controller: $recovery_controller
              impact_torque_nm: $impact_torque_nm
              impact_min_s: $impact_min_s
      - check: {key: /mission/bar, op: "==", value: 6}
      - end_seated: {point: B}
