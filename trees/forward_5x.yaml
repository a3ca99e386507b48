# The paper's five consecutive forward brachiations (Sec. V, Table IV), bars 0.34 m apart,
# each recovering via Z -> ZF -> FC when a catch misses.
# The robot starts in B: hook_2 on bar 0, the motor arm (hook_1) supporting on bar 1. Each
# BF moves the support one bar on, so five BFs carry it over six support bars (1..6); the
# ladder needs bar 0 for the first back hook, seven bars in all.
version: 1
name: forward_5x
description: Five forward brachiations, support bar 1 -> 6, with recovery.
include: [lib/brachiation.yaml]
# pause_s: 1 s at rest in B before each BR; reseat_s: 0.5 s closing the elbow after each
# support switch, which re-seats an old support hook a landing left beside its groove
# (trees/lib/brachiation.yaml, docs/rl.md). The BF plans start at the release state the
# scene measures from rest; straight after a catch the robot still rocks. Issue 16 asks for
# BR straight after each catch. Measured without either step: in the undelayed simulation
# pd and tvlqr 10/10 (23.5 s; acromonk run --seed 0..9), but on the virtual robot, whose
# torque lands one period after its reading, tvlqr 2/10 idle (benchmarks/
# bench_virtual_load.py: 8 stops at elbow rates 20.4-26.5 rad/s, in the 4th BF or earlier).
# With both steps the virtual robot flies 10/10 (configs/README.md), so they stay until a
# release from a rocking robot is planned for.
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
