# Forward brachiation along a ladder with uneven gaps (0.33, 0.35, 0.34, 0.35 m).
# LIMIT: every swing flies the shipped plans, made for 0.34 m, although the fixed points
# B and F (and so a plan's start and end states) move with the gap; how far from 0.34 m
# a plan still catches is not measured yet. Gaps across the paper's 0.22-0.58 m need a
# plan per gap, given to the swing as its own 'trajectory:' (docs/trees.md, "Irregular
# ladders"). The conditions and the bookkeeping (at_fixed_point, switch_support) already
# use the real bar positions.
version: 1
name: irregular_ladder
description: Four forward brachiations on a ladder with uneven gaps, with recovery.
include: [lib/brachiation.yaml]
params: {controller: pd, recovery_controller: tvlqr}
ladder: {bars_m: [0.0, 0.33, 0.68, 1.02, 1.37, 1.71]}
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
      - check: {key: /mission/bar, op: "==", value: 5}
