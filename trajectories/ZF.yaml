# ZF: from hanging at rest (Z) to F, the swing hook above the bar ahead (the recovery swing).
# The authors' settings (hyperparameters_ZF.txt; paper Table II, Sec. III-C), except where a
# comment says why the MuJoCo contact scene (acromonk_bt/sim) needs otherwise (as for BF).
behavior: ZF
x0: [0.0, 0.0, 0.0, 0.0]  # hanging at rest: the scene starts Z there, for either arm
# xf as BF's (trajectories/BF.yaml): on the support arm's arc through the bar ahead
# (planning.retarget.arc_approach_state(pinned, [0.34, 0], 0.015, 0.08, -1.0)), groove 29 mm
# above the bar, elbow still, coming down at 1 rad/s; the swing node holds q2 from there until
# the hook touches the bar (trees/lib/brachiation.yaml, hold_s). The authors' xf (39 deg,
# 110 deg, -3, -2.5 rad/s) sends the hook into the bar. A shoulder offset of 0.14 rad (more
# margin for a short swing) landed the ZF itself, but the drop onto the bar then unseated the
# old support hook and the next BR failed in 2 of 6 seeds.
# (The per-gap plans shift its elbow offset by retarget.GAP_ARRIVAL_ELBOW_BY_AHEAD's rule:
# -0.02 rad at 0.58 m, where +0.015 left the hook on top of the bar; docs/trees.md.)
xf: [0.7143871273149908, 2.0150310416252073, -1.0, 0.0]
time_weight: 50.0  # W: reach the bar ahead quickly
# the authors' 0.5 s guess, and 2 s: the straight lines, used only without
# initial_guess_plan_by_support (the per-gap ZF plans, planning.retarget.for_gaps)
initial_guess_durations_s: [0.5, 2.0]
state_weight_diag: [0.0, 0.0, 1.0, 1.0]  # Q
torque_weight: 100.0  # R
state_limit: [2.0943951023931953, 2.8797932657906435, 10.0, 10.0]  # (120 deg, 165 deg, rad/s)
torque_limit_nm: 3.0
# 40 knots, not the authors' 20: their 20-knot plan's RK4 rollout ends 24 rad/s off in dq2;
# with 40 the end error is < 0.01 (hook_1) and < 0.1 (hook_2) in every component
n_knots: 40
min_time_step_s: 0.1  # the authors' interval bounds; the duration's bounds below replace them
max_time_step_s: 0.8
# T anywhere in 1.5-8 s, each interval T / 39 (issue 16): with 0.1 s per interval T >= 3.9 s,
# and the plans were 3.9-4.2 s.
min_duration_s: 1.5
max_duration_s: 8.0
# From the authors' own ZF plan (ZF.authors_plan.yaml: their 3.01 s swing-up, its ends moved onto
# x0 and xf), with IPOPT's warm-start options as BF: hook_1 2.953 s in 39 iterations. hook_2
# from there came to 5.34 s (a pumping swing-up, cost 603); from hook_1's plan (the pinned
# coordinates mean the same geometry on both arms, as ZB) 2.932 s, cost 478. Plan hook_1 first.
initial_guess_plan_by_support:
  hook_1: ZF.authors_plan.yaml
  hook_2: ZF.hook_1.yaml
warm_start_from_plan: true
zero_initial_torque: true
hold_initial_guess_duration: false
ladder_spacing_m: 0.34
bar_clearance_m: 0.01
damping: true  # the scene has the URDF's joint damping (as BF)
hook_clearance_m: 0.005  # the whole hook shell 5 mm off the bars (as BF)
# Per-gap plans (retarget.for_gaps, trajopt --ladder --fast) that miss issue 16's ZF <= 3.01 s
# (the authors'), measured: ZF 0.30 -> 0.58 m (paper_ladder/) hook_1 3.033 s from ZF.hook_1.yaml
# (217 iterations; the bar ahead 0.24 m further than the authors' 0.34 m), hook_2 4.161 s: from
# ZF.hook_2.yaml 300 iterations (the shell 1.9 mm inside a bar), from the hook_1 plan for the gap
# infeasible, from ZF.hook_1.yaml 300 iterations, each with the torque at its 3.0 N m bound; the
# straight line at the authors' pace converges. Tried since (issue 16's session, /tmp scripts on
# the per-gap config as `trajopt all` builds it): hook_1 with max_duration_s 3.0 (3.01) from its
# plan converges, T 3.010 s at 3.01, cost 504.14 against 503.96 (76 iterations), but a bound in
# this file binds hook_2 too, whose `trajopt all` chain would then fail four solves (each 300
# iterations, ~5 min) before the straight line, so it is not shipped; hook_2 from ZF.hook_2.yaml
# with 1000 iterations: infeasible (509 iterations, T 2.95 s, the shell 2.3 mm inside a bar);
# from hook_1's per-gap plan with T <= 3.0 s: 300 iterations (cost 913, the torque 2.98 N m);
# with the torque bound raised to 3.3 N m (T free): infeasible, T 2.99 s, the torque only 2.81
# N m, the shell 0.24 mm inside a bar: with more torque allowed the shell's clearance, not
# the torque, stops it.
