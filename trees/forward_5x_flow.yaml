# Five forward brachiations that flow (issue 20): each landing's contact starts the next
# release, no FC, no pause, no separate catch (trees/lib/brachiation.yaml,
# forward_brachiation_flow; docs/trees.md, "The flowing gait"). Bars 0.34 m apart, the
# robot starts in B (hook_2 on bar 0, hook_1 supporting on bar 1) as forward_5x does.
# The last landing is seated by FC's re-seat push (1.5 N m, 0.5 s): the mission ends in B.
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
      - catch: {name: seat the last landing, kind: FC, idle_s: 0.0, duration_s: 0.5, torque_nm: 1.5}
      - check: {key: /mission/bar, op: "==", value: 6}
