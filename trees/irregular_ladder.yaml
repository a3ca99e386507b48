# Forward brachiation along a ladder with uneven gaps (0.25, 0.35, 0.45, 0.45, 0.45 m), with
# recovery. Every swing flies the plan made for the gaps around its support bar (gap_plans:
# trajectories/irregular_ladder/, made by
#   acromonk trajopt all --ladder trees/irregular_ladder.yaml --fast --out trajectories/irregular_ladder
# ): BF from the release state the contact scene measures at the gap behind, to the arc
# approach above the bar ahead; ZF (the recovery) from rest to the same end. gap_plan_pace
# fast: each plan solved from the shipped 0.34 m plan of its behaviour and arm, BF
# 1.89-1.97 s (BF 0.45 -> 0.45 m hook_1, the third BF, 1.973 s since the per-gap release
# margin of the hook shell, trajectories/BF.yaml; 4.46 s before); ZF 2.93-2.97 s.
# The gaps never shrink: towards a bar nearer than the one behind the planner's plans drive
# the hook shell into the bar ahead and are refused; after 0.45 m a 0.50 m gap lands with
# tvlqr but not with pd. docs/trees.md, "Irregular ladders", has these measurements and the
# campaign. The robot starts in B: hook_2 on bar 0, hook_1 supporting on bar 1; four BFs
# carry the support to bar 5. pause_s: 1 s at rest in B before each BR, as forward_5x (the
# plans start at the release from rest).
version: 1
name: irregular_ladder
description: Four forward brachiations on gaps of 0.25-0.45 m, per-gap plans, recovery.
include: [lib/brachiation.yaml]
params: {controller: pd, recovery_controller: tvlqr, pause_s: 1.0, gap_plan_pace: fast}
ladder: {bars_m: [0.0, 0.25, 0.60, 1.05, 1.50, 1.95]}
start: {fixed_point: B, support_bar: 1, support: hook_1}
max_time_s: 240
root:
  sequence:
    name: irregular ladder
    memory: true
    children:
      - repeat:
          num_success: 4
          child:
            forward_brachiation:
              controller: $controller
              recovery_controller: $recovery_controller
              pause_s: $pause_s
              gap_plans: irregular_ladder
              # the BF hook came down slowly and stopped on top of the bar ahead, q2 0.02 rad
              # short of the plan's end, where FC cannot seat it: hold on to within 0.01 rad
              # (docs/trees.md, "Irregular ladders")
              hold_tolerance_rad: 0.01
      - check: {key: /mission/bar, op: "==", value: 5}
      - end_seated: {point: B}
