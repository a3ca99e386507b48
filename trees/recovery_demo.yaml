# Start hanging in Z from bar 1 (as after a missed catch or a disturbance): the first
# forward brachiation finds the robot not at B, so it recovers with Z -> ZF -> FC onto
# bar 2; the mission then continues with ordinary BR -> BF -> FC brachiations to bar 4.
version: 1
name: recovery_demo
description: From Z on bar 1, recover onto bar 2, then brachiate forward to bar 4.
include: [lib/brachiation.yaml]
# The ZF swing-up flies recovery_controller (tvlqr): it swings up from rest for ~3 s, and only
# full-state feedback corrects the unactuated shoulder's drift on the way (with tvlqr the
# first ZF landed in 10/10 seeds; with pd in 8/10, the mission completing 9/10; with the
# 4.1 s plans 7/10, the ZF 0.1 rad short).
# pause_s: 1 s at rest in B before each BR, as forward_5x (a release from a swinging B misses).
params: {controller: pd, recovery_controller: tvlqr, pause_s: 1.0}
ladder: {n_bars: 6, spacing_m: 0.34}
start: {fixed_point: Z, support_bar: 1, support: hook_1}
max_time_s: 180
root:
  sequence:
    name: recovery demo
    memory: true
    children:
      - repeat:
          num_success: 3
          child:
            forward_brachiation:
              controller: $controller
              recovery_controller: $recovery_controller
              pause_s: $pause_s
      - check: {key: /mission/bar, op: "==", value: 4}
      - end_seated: {point: B}
