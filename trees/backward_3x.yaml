# Three backward brachiations (FR -> FB -> BC), each recovering via Z -> ZB -> BC on a miss.
# The paper could not make backward brachiation reliable on the robot (Sec. VI); this is
# the same tree run in simulation.
# The robot starts in F: the motor arm (hook_1) supporting on bar 4, hook_2 on bar 5 ahead.
# Each FB moves the support one bar back: 4 -> 3 -> 2 -> 1.
version: 1
name: backward_3x
description: Three backward brachiations, support bar 4 -> 1, with recovery.
include: [lib/brachiation.yaml]
params: {controller: pd, recovery_controller: tvlqr, pause_s: 0.0}
ladder: {n_bars: 6, spacing_m: 0.34}
start: {fixed_point: F, support_bar: 4, support: hook_1}
max_time_s: 180
root:
  sequence:
    name: backward 3x
    memory: true
    children:
      - repeat:
          num_success: 3
          child:
            backward_brachiation:
              controller: $controller
              recovery_controller: $recovery_controller
              pause_s: $pause_s
      - check: {key: /mission/bar, op: "==", value: 1}
