# BF: release from B (swing hook on the bar behind), swing to F (above the bar ahead).
# The authors' settings (hyperparameters_BF.txt; paper Table II, Sec. III-C), except where a
# comment says why the MuJoCo contact scene (acromonk_bt/sim) needs otherwise.
behavior: BF
x0: [-0.631562, -1.872709, -0.633643, 1.456502]  # the paper's x_BR0 (kept for reference)
# The release states our scene measures (BR, +2.5 N m until dq2 > 1.45 rad/s, as the tree
# flies it; issue 4 allows this): the arms differ (asymmetric robot), and both differ from
# x_BR0 by up to 0.1 rad and 1 rad/s.
x0_by_support:
  hook_1: [-0.526, -1.96, -0.47, 1.99]
  hook_2: [-0.524, -1.958, -0.283, 2.487]
# xf by IK on the support arm's arc through the bar ahead (planning.retarget.
# arc_approach_state(pinned, [0.34, 0], 0.015, 0.06, -1.0)): q2 is the elbow angle that puts
# the groove on the bar centre (IK: q = (0.6344, 2.0000)) plus 0.015 rad, q1 is 0.06 rad past
# it (groove 22 mm above the bar), moving down at dq1 = -1.0 rad/s with the elbow still
# (-1.5 landed hook_1 in 34/40 sigma_BR0 trials, -1.0 in 39/40: the hold then gathers less
# speed, and a harder impact knocks the old support hook off its bar). The swing node then
# holds q2 until the hook touches the bar (trees/lib/brachiation.yaml, hold_s). Measured in
# the scene, holding q2 from there: the hook seats with the paper's catch for every q1 offset
# 0.02-0.14 rad above the bar and dq1 0..-3 rad/s, while q2 is within -0.01..+0.03 rad of the
# IK value (hook_2: -0.02..+0.03), hence the +0.015. The paper's xf (1.66 m/s onto the bar,
# groove 2 cm past it) knocks the support hook off or drives the hook shell into the bar.
# The arrival's height is work the motor supplies (issue 16): from 0.08 rad (groove 29 mm
# up) to 0.06 the plan's elbow work fell 1.547 -> 1.440 J (hook_1; with energy_weight).
# Lower or slower, measured (100 sigma_BR0 trials, acromonk bench --scenarios
# initial_noise_br0; R 20): 0.05 rad at -0.5 rad/s (1.28 J) and 0.065 at -0.5 landed pd 99
# (seed 84: the shoulder 0.06 rad behind the plan, the hook met the bar's side); 0.06 at -0.7
# rad/s (R 100: 1.389 J) landed pd 100, but the flowing gait's impact release starts from this
# landing, and under one period of actuation delay (benchmarks/bench_latency.py --tree
# trees/forward_5x_flow.yaml, seeds 0-9) it flew pd 8/10, tvlqr 6/10 from -0.7 rad/s against
# pd 10/10, tvlqr 10/10 from -1.0. The per-gap plans keep the 0.08 rad, -1.0 rad/s approach
# (planning.retarget.GAP_ARRIVAL), the elbow +0.015 rad up to 0.45 m ahead and falling to
# -0.02 rad at 0.58 m, where the scene seats the hook for -0.04..0.00 rad and +0.015 left it
# on top of the bar (GAP_ARRIVAL_ELBOW_BY_AHEAD).
xf: [0.6943871273149909, 2.0150310416252073, -1.0, 0.0]
time_weight: 50.0  # W: reach the bar ahead quickly
initial_guess_durations_s: [2.0]  # the authors' guess; T free from the start
state_weight_diag: [0.0, 0.0, 1.0, 1.0]  # Q
torque_weight: 100.0  # R
# E, per J of the elbow's planned signed work (Table IV's energy; the authors': 0). In the
# scene the work is set by the joints' damping, not by u^2: the 1.93 s plan of W 50, R 100
# spent 2.098 J of elbow work, of which 1.892 J went into damping (elbow 1.51, shoulder 0.39;
# the change of the robot's energy, x0 -> xf, 0.207 J), and flew forward_5x (pd, seed 0) in
# 11.07 J, 2.06-2.16 J per BF. Weighing the work (E 20, 50, 100, 200, 300: hook_1 1.700, 1.596,
# 1.547, 1.520, 1.512 J at the earlier xf, 0.08 rad) slows the elbow (dissipation 1.34 J) and
# shortens T too (1.93 -> 1.88 s). R 20 saved 0.04 J more; R stays the authors'.
energy_weight: 100.0
state_limit: [2.0943951023931953, 2.8797932657906435, 10.0, 10.0]  # (120 deg, 165 deg, rad/s)
torque_limit_nm: 3.0
# 40 knots, not the authors' 20: with 20 the hook_2 plan's dynamics residual reached
# 30-89 rad/s^2 and its open-loop rollout diverged; 40 keeps the RK4 end error < 0.2 rad/s.
n_knots: 40
min_time_step_s: 0.1  # the authors' interval bounds; the duration's bounds below replace them
max_time_step_s: 0.8
# The robot's pace (issue 16): T anywhere in 1.5-8 s, each interval T / 39, so that no knot
# bound sets the duration (with 0.1 s per interval T >= 3.9 s: the 4.4 s, three-pump plans).
min_duration_s: 1.5
max_duration_s: 8.0
# From the straight line the relaxed stage brings the hook up on the far side of the bar
# ahead, its shell 19-20 mm inside that bar in the last 0.15 s, and the full problem is then
# infeasible (T 2.12 / 1.93 s), also with 7 shell checks per segment or 30 knots. The 1.9 s
# plans of the mesh-hook scene (identified joints, branch pace: BF.mesh_scene.*.yaml) rise
# on the near side, as the robot does, and keep this scene's hook shell off the bars too:
# from them, with IPOPT's warm-start options, the full problem converges in 12-14
# iterations (from IPOPT's default barrier the first iterations leave that path: hook_2
# stopped at 300 iterations, T 2.00 s, cost 613, and neither arm converged in 4 CPU-min).
initial_guess_plan_by_support:
  hook_1: BF.mesh_scene.hook_1.yaml
  hook_2: BF.mesh_scene.hook_2.yaml
warm_start_from_plan: true
zero_initial_torque: true
hold_initial_guess_duration: false
ladder_spacing_m: 0.34
bar_clearance_m: 0.01
# The scene has the URDF's damping (0.044 hook on bar, 0.06 elbow): planned without it, q1
# lagged the plan by ~0.3 rad near T.
damping: true
# The whole hook shell (not only its groove) 5 mm off the bars, capped at what x0 (just off
# the bar behind) and xf (at the mouth of the bar ahead) allow: with the groove alone the
# plans drove the hook 16-17 mm through the bar ahead.
hook_clearance_m: 0.005
# Per-gap plans (retarget.for_gaps; trajopt --ladder --fast, trajopt all): the hook shell may
# come 0.1 mm closer to the bar behind than the release state has it (release_shell_margin_m,
# set by for_gaps; 0 here). hook_1's release at 0.45 m behind leaves the shell 0.46 mm off that
# bar moving away at only 2.3 mm/s (the other releases 13-16 mm/s), and with u(0) = 0 no
# one-pump plan kept it at 0.46 mm: every warm start stopped at IPOPT's 300 iterations or was
# infeasible, the torque at its 3.0 N m bound, and a continuation onto that release converged
# up to 99.4 % of the way and not at it (the plans were the straight line at the authors' pace,
# 4.458 s to 0.45 m, and 5.588 s to 0.30 m). With the margin (0.1 mm, 0.3 mm or half the gap:
# the same plans) both converge from BF.hook_1.yaml in 10 / 13 iterations: BF 0.45 -> 0.45 m
# hook_1 1.973 s, BF 0.45 -> 0.30 m hook_1 1.807 s, the shell 0.425 mm off the bar at every
# 1 kHz sample (0.04 mm under the release's, at t = 10 ms). (u(0) free instead converged too,
# 1.974 s, u(0) 0.39 N m; not shipped: it would free the start torque of every per-gap plan.)
# Re-solved with the margin from themselves, the other per-gap BF plans move by under 2e-6
# rad but BF 0.30 -> 0.58 m hook_2 (release gap 0.238 mm, 2.4 mm/s): 1.1 mrad, shell 0.026 mm
# (with 0.3 mm its shell went 0.1 mm into the bar between the checks, which the planner's
# refinement now chases too: planning/planner.py).
