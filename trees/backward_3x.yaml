# Three backward brachiations (FR -> FB -> BC), each recovering via Z -> ZB -> BC on a miss.
# The paper could not make backward brachiation reliable on the robot (Sec. VI). In the
# MuJoCo scene, every command within the motor's 3.5 N m (FR -3.5/+3.5 N m, the FB swings
# <= 2.0 N m; README's mission table, seeds 0-9, mujoco 4.1.0): tvlqr completes 10/10
# missions with no recovery, pd 10/10, six through recoveries (PD's FB from hook_1 ends
# ahead of its plan, aimed for tvlqr, and bounces off the bar behind). On the virtual robot
# (--backend hw --hw-config configs/virtual.yaml, its one period of actuation delay) tvlqr
# 10/10 seeds, 16.7 s, and pd 10/10 (seeds 3, 8 through one recovery, 40.3 s; configs/README.md:
# the deadline stops of seed 4 on main were the host stopping the machine); with one
# period of delay in the scene
# (benchmarks/bench_latency.py) tvlqr 10/10 (seed 9 after two ZB recoveries), pd 10/10
# (seeds 0, 1 after one, two); 0/3 on the virtual robot before FR's kick end was judged
# for the delayed torque (configs/README.md, "FR under the delay").
# The robot starts in F: the motor arm (hook_1) supporting on bar 4, hook_2 on bar 5 ahead.
# Each FB moves the support one bar back: 4 -> 3 -> 2 -> 1.
version: 1
name: backward_3x
description: Three backward brachiations, support bar 4 -> 1, with recovery.
include: [lib/brachiation.yaml]
# controller: tvlqr (10/10; pd above). pause_s: 1 s at rest in F before each
# FR, as forward_5x pauses before BR (FR was measured from 0-1 s at rest).
params: {controller: tvlqr, recovery_controller: tvlqr, pause_s: 1.0}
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
      - end_seated: {point: F}
