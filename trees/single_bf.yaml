# One forward brachiation (BR -> BF -> FC) from B on bar 1: the paper's single-swing benchmark.
version: 1
name: single_bf
description: One BF brachiation from bar 1 to bar 2 of the paper's 0.34 m ladder.
include: [lib/brachiation.yaml]
params: {controller: pd, recovery_controller: tvlqr}
ladder: {n_bars: 6, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 1, support: hook_1}
max_time_s: 90
root:
  sequence:
    name: single BF
    memory: true
    children:
      - forward_brachiation: {controller: $controller, recovery_controller: $recovery_controller}
      - check: {key: /mission/bar, op: "==", value: 2}
      - end_seated: {point: B}
