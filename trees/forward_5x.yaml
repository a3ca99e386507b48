# The paper's five consecutive forward brachiations (Sec. V, Table IV), bars 0.34 m apart,
# each recovering via Z -> ZF -> FC when a catch misses.
# The robot starts in B: hook_2 on bar 0, the motor arm (hook_1) supporting on bar 1. Each
# BF moves the support one bar on, so five BFs carry it over six support bars (1..6); the
# ladder needs bar 0 for the first back hook, seven bars in all.
version: 1
name: forward_5x
description: Five forward brachiations, support bar 1 -> 6, with recovery.
include: [lib/brachiation.yaml]
# BR straight after each catch and support switch, as the robot flies it (paper Sec. V;
# issue 16): no pause and no re-seat step. Measured on the 4.4 s BF plans (acromonk run
# --tree trees/forward_5x.yaml --controller pd|tvlqr --seed 0..9): without either, pd and
# tvlqr 10/10 (23.5 s), as with pause 1 s + re-seat 0.5 s (31.0 s); pause 0.1/0.3/1.0 s
# without the re-seat 5/5 each (seeds 0-4, 24.0/25.0/28.5 s). Without the rest a BF can
# start off its plan (pd seed 3: the 4th BF's elbow 1.9 rad/s slow, 3.0 N m at its start).
params: {controller: pd, recovery_controller: tvlqr}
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
      - check: {key: /mission/bar, op: "==", value: 6}
