# Two forward brachiations with the shipped recovery (trees/lib/brachiation.yaml), as
# forward_5x: the impulse-recovery test pushes the first BF swing off its catch.
version: 1
name: impulse_2x
description: Two forward brachiations, support bar 1 -> 3, with recovery.
include: [lib/brachiation.yaml]
params: {controller: tvlqr, pause_s: 1.0}
ladder: {n_bars: 5, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 1, support: hook_1}
max_time_s: 150
root:
  sequence:
    name: forward 2x
    memory: true
    children:
      - repeat:
          num_success: 2
          child: {forward_brachiation: {controller: $controller, pause_s: $pause_s}}
      - check: {key: /mission/bar, op: "==", value: 3}
