# The paper's five consecutive forward brachiations (Sec. V, Table IV), bars 0.34 m apart,
# each recovering via Z -> ZF -> FC when a catch misses.
# The robot starts in B: hook_2 on bar 0, the motor arm (hook_1) supporting on bar 1. Each
# BF moves the support one bar on, so five BFs carry it over six support bars (1..6); the
# ladder needs bar 0 for the first back hook, seven bars in all.
version: 1
name: forward_5x
description: Five forward brachiations, support bar 1 -> 6, with recovery.
include: [lib/brachiation.yaml]
# pause_s: 1 s at rest in B before each BR. The BF plans start at the release state the
# scene measures from rest; straight after a catch and support switch the robot still rocks,
# the release comes out different and the next swing may miss (measured: without the pause
# 8/10 seeds with pd and 7/10 with tvlqr complete the mission, with it 10/10 and 10/10).
# reseat_s: 0.5 s closing the elbow after each support switch re-seats an old support hook a
# landing left beside its groove (trees/lib/brachiation.yaml, docs/rl.md).
params: {controller: pd, recovery_controller: tvlqr, pause_s: 1.0, reseat_s: 0.5}
ladder: {n_bars: 7, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 1, support: hook_1}
max_time_s: 240
root:
  sequence:
    name: forward 5x
    memory: true
    children:
      - repeat:
          num_success: 5
          child:
            forward_brachiation:
              controller: $controller
              recovery_controller: $recovery_controller
              pause_s: $pause_s
              reseat_s: $reseat_s
      - check: {key: /mission/bar, op: "==", value: 6}
