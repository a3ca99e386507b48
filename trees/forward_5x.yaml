# The paper's five consecutive forward brachiations (Sec. V, Table IV), bars 0.34 m apart,
# each recovering via Z -> ZF -> FC when a catch misses.
# The robot starts in B: hook_2 on bar 0, the motor arm (hook_1) supporting on bar 1. Each
# BF moves the support one bar on, so five BFs carry it over six support bars (1..6); the
# ladder needs bar 0 for the first back hook, seven bars in all.
version: 1
name: forward_5x
description: Five forward brachiations, support bar 1 -> 6, with recovery.
include: [lib/brachiation.yaml]
# No pause and no re-seat: each BR starts right after the catch, as the robot brachiates.
# Both were there because, under the actuation delay (the virtual robot's torque lands one
# period after its reading), the hook_1 BF's hook touched the bar ahead ~0.13 s before its
# plan ended and the swing's hold stepped the elbow to the plan's final angle (-3 N m, the
# elbow closing at 2.6 rad/s at the catch): the landing pulled the old support hook out of
# its groove, and the next BR, with nothing to lift, flung the elbow to 11-17 rad/s (the
# 20 rad/s stop). The hold now follows the plan's elbow to its end (docs/trees.md, "swing").
# Measured without pause and re-seat, seeds 0-9 (docs/trees.md, "Brachiating without a
# pause"): simulation pd and tvlqr 10/10; one period of latency 10/10 each; the virtual robot
# pd 10/10, tvlqr 10/10, 23.3-23.6 s, 15.4-15.6 J, every command within 2.5 N m (the 4.4 s
# BF plans). On the 1.9 s plans: simulation 10/10 each, 11.34 / 11.35 s, 11.05 / 11.07 J
# and one period of latency (benchmarks/bench_latency.py) pd 10/10, tvlqr 8/10 (seeds 0 and
# 6 stop at the 20 rad/s elbow-rate limit); the virtual robot, seeds 0-1: 4/4, 11.2-11.4 s.
# On the 1.87 s energy-weighted plans: simulation 10/10 each, 11.06 / 11.06 s, 8.03 / 8.03
# J; one period of latency pd 10/10, tvlqr 10/10, 11.07-11.12 s, the elbow within 6.3 rad/s.
# The RL policy (--controller rl) flies its swings on its own clock: the 66 min fine-tunes
# complete 9 of 10 seeds without a rest (seed 0 fails after two recoveries); the policies
# before them 7 of 10, 10 of 10 with --param pause_s=1.0 (docs/rl.md). The catches re-seat
# a hook their landing left out of its groove (docs/trees.md, "The catch's seat phase").
params: {controller: pd, recovery_controller: tvlqr, pause_s: 0.0}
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
      - check: {key: /mission/bar, op: "==", value: 6}
      - end_seated: {point: B}
