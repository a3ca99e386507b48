# Forward brachiation from the narrow end of the paper's range of gaps (0.22-0.58 m): gaps
# 0.22, 0.45, 0.45 m, so the two BFs fly 0.22 -> 0.45 and 0.45 -> 0.45 m, with recovery.
# Issue 16's 0.58 m and 0.45 -> 0.30 m step (a nearer bar) are in trees/paper_ladder.yaml,
# whose per-gap plans start from the 1.9 s plans: from the straight line (the authors'
# pace) BF 0.45 -> 0.30 m was infeasible or at its iteration limit on both arms
# (docs/trees.md, "Irregular ladders"). At 0.22 m behind BR lifts hook_1 only at its
# second, 3 N m try (trees/lib/brachiation.yaml). Every swing flies the plan made for
# the gaps around its support bar (gap_plans: trajectories/range_ladder/, made by `acromonk trajopt all`, or
#   acromonk trajopt all --ladder trees/range_ladder.yaml --fast --out trajectories/range_ladder
# ): BF from the release state the contact scene measures at the gap behind, to the arc
# approach above the bar ahead; ZF (the recovery) from rest to the same end. gap_plan_pace
# fast: each plan solved from the shipped 0.34 m plan of its behaviour and arm: the two BFs
# fly 1.94 s (0.22 -> 0.45 m, hook_1) and 1.97 s (0.45 -> 0.45 m, hook_2); ZF 2.93-2.97 s
# (BF 0.45 -> 0.45 m hook_1, not flown, 1.973 s: trajectories/BF.yaml). The robot
# starts in B: hook_2 on bar 0, hook_1 supporting on bar 1; two BFs carry the support to
# bar 3. pause_s: 1 s at rest in B before each BR, as irregular_ladder (the plans start at
# the release from rest).
version: 1
name: range_ladder
description: Two forward brachiations on gaps of 0.22, 0.45 and 0.45 m, per-gap plans, recovery.
include: [lib/brachiation.yaml]
params: {controller: pd, recovery_controller: tvlqr, pause_s: 1.0, gap_plan_pace: fast}
ladder: {bars_m: [0.0, 0.22, 0.67, 1.12]}
start: {fixed_point: B, support_bar: 1, support: hook_1}
max_time_s: 240
root:
  sequence:
    name: range ladder
    memory: true
    children:
      - repeat:
          num_success: 2
          child:
            forward_brachiation:
              controller: $controller
              recovery_controller: $recovery_controller
              pause_s: $pause_s
              gap_plans: range_ladder
      - check: {key: /mission/bar, op: "==", value: 3}
      - end_seated: {point: B}
