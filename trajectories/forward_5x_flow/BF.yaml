# BF of the flowing gait (trees/lib/brachiation.yaml, forward_brachiation_flow): the forward
# brachiation whose landing's contact starts the next release. Everything as
# trajectories/BF.yaml (which forward_5x and the other missions fly) except the arrival.
# Re-make: acromonk trajopt BF --config trajectories/forward_5x_flow/BF.yaml
#          --out trajectories/forward_5x_flow
behavior: BF
x0: [-0.631562, -1.872709, -0.633643, 1.456502]  # the paper's x_BR0 (kept for reference)
# The BF after an impact release starts where a BF after BR from rest does: the flowing
# landing hands on 0-7 % of its kinetic energy (docs/impact.md, "What the landing hands on";
# estimated at the BF starts of forward_5x_flow: q within 0.01 rad of these, dq1 -0.1..-1.0,
# dq2 1.5-2.7 rad/s). So x0 is the release state BF.yaml plans from.
x0_by_support:
  hook_1: [-0.526, -1.96, -0.47, 1.99]
  hook_2: [-0.524, -1.958, -0.283, 2.487]
# The arrival. Its height and speed above the bar ahead are work the motor supplies and the
# landing takes (the kinetic energy is not handed on), so the flow's plans arrive lower than
# BF.yaml's: planning.retarget.arc_approach_state(pinned, [0.34, 0], 0.015, 0.05, -1.0),
# q1 0.05 rad past the IK pose (BF.yaml: 0.06), moving down at the same -1.0 rad/s. The
# planned elbow work fell 1.440 -> 1.387 J (hook_1) and 1.585 -> 1.519 J (hook_2); T 1.873 /
# 1.878 s (BF.yaml's 1.874 / 1.880 s). Lower arrivals save more and fly the undelayed
# simulation as well, but not the virtual robot's one period of actuation delay
# (benchmarks/bench_latency.py --tree trees/forward_5x_flow.yaml --controllers tvlqr, seeds
# 0-9; BF.yaml's plans: 8/10, these: 8/10): 0.03 rad at -1.0 rad/s (1.290 / 1.394 J; pd
# 10.07 s 7.36 J, tvlqr 10.11 s 7.39 J, 10/10 each, benchmarks/mission_matrix.py) flew
# tvlqr 6/10 delayed, and 9/10 on the virtual robot (seed 2 stopped at 22 rad/s twice);
# 0.04 rad at -0.7 rad/s (1.292 / 1.395 J; pd 9.98 s 7.37 J, tvlqr 10.17 s 7.41 J) and 0.05
# rad at -0.5 rad/s (1.318 / 1.428 J; 10.14 / 10.23 s, 7.56 / 7.55 J: the hold until the
# touch grew to 0.1-0.29 s) were flown undelayed only (-0.7 rad/s under the delay: BF.yaml).
xf: [0.6843871273149909, 2.0150310416252073, -1.0, 0.0]
time_weight: 50.0
initial_guess_durations_s: [2.0]
state_weight_diag: [0.0, 0.0, 1.0, 1.0]
torque_weight: 100.0
energy_weight: 100.0
state_limit: [2.0943951023931953, 2.8797932657906435, 10.0, 10.0]
torque_limit_nm: 3.0
n_knots: 40
min_time_step_s: 0.1
max_time_step_s: 0.8
# A faster BF does not pay in this scene (T held, BF.yaml's weights and arrival, hook_1):
# 1.70 s 2.14 J, 1.60 s 3.27 J of planned elbow work, 1.50 s no plan (IPOPT's iteration
# limit); hook_2 found none at 1.50-1.70 s (docs/impact.md).
min_duration_s: 1.5
max_duration_s: 8.0
initial_guess_plan_by_support:
  hook_1: BF.mesh_scene.hook_1.yaml
  hook_2: BF.mesh_scene.hook_2.yaml
warm_start_from_plan: true
zero_initial_torque: true
hold_initial_guess_duration: false
ladder_spacing_m: 0.34
bar_clearance_m: 0.01
damping: true
hook_clearance_m: 0.005
