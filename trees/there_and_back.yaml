# Three bars forward, three back, two forward again: the shipped subtrees compose as written.
# The robot starts in B: hook_2 on bar 0, hook_1 supporting on bar 1. Each brachiation
# moves the pair of bars the hooks hold by one: {0,1} -> {3,4} -> {0,1} -> {2,3}. The turns
# need no node of their own: after a forward brachiation the robot is in B on bar 4, which
# backward_brachiation takes as F on bar 3 from the other hook (a support switch, no
# motion); after the backward ones it is in F on bar 0, which forward_brachiation takes as
# B on bar 1. The support bar goes 1 -> 4 -> 0 -> 3.
# On the virtual robot (--backend hw --hw-config configs/virtual.yaml, one period of
# actuation delay) tvlqr completes 9/10 seeds (seed 1: the second backward FR, from hook_2,
# threw its FB off; completed when re-run; 10/10 at 14:00 on branch frh2, seeds 4 and 9
# through one recovery); with one period of delay in the scene
# (benchmarks/bench_latency.py) 10/10; 0/3 before FR's kick end was judged for the
# delayed torque (configs/README.md, "FR under the delay").
version: 1
name: there_and_back
description: Three forward, three backward, two forward brachiations, with recovery.
include: [lib/brachiation.yaml]
# controller: tvlqr, for both directions (backward_3x: tvlqr 10/10 seeds, pd 10/10;
# forward_5x: both 10/10). pause_s: 1 s at rest before each release, as forward_5x and
# backward_3x (the plans start at the release from rest). No re-seat step: the catch
# seats its hook (its seat phase, docs/trees.md).
params: {controller: tvlqr, recovery_controller: tvlqr, pause_s: 1.0}
ladder: {n_bars: 5, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 1, support: hook_1}
max_time_s: 360
root:
  sequence:
    name: there and back
    memory: true
    children:
      - repeat:
          name: 3 forward
          num_success: 3
          child:
            forward_brachiation:
              controller: $controller
              recovery_controller: $recovery_controller
              pause_s: $pause_s
      - repeat:
          name: 3 backward
          num_success: 3
          child:
            backward_brachiation:
              controller: $controller
              recovery_controller: $recovery_controller
              pause_s: $pause_s
      - repeat:
          name: 2 forward
          num_success: 2
          child:
            forward_brachiation:
              controller: $controller
              recovery_controller: $recovery_controller
              pause_s: $pause_s
      - check: {key: /mission/bar, op: "==", value: 3}
      - end_seated: {point: B}
