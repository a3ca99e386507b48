# ZB exactly as the authors configured it (hyperparameters_ZB.txt; paper Table II, Sec. III-C):
# N = 20, no damping, the paper's xf. The shipped plans come from ../ZB.yaml, changed where
# the contact scene needs it (each change says why there).
behavior: ZB
x0: [0.0, 0.0, 0.0, 0.0]  # hanging at rest
xf: [-0.5585053606381855, -1.9722220547535925, -0.5, -3.0]  # (-32 deg, -113 deg, -0.5, -3)
time_weight: 0.0
# Held durations: 2.5 s is the authors' basin; 3.5 s one cheaper swing. Longer ones (6 s)
# cost less still, but with h > 0.3 s the splines stray far from the dynamics.
initial_guess_durations_s: [2.5, 3.5]
state_weight_diag: [0.0, 0.0, 1.0, 1.0]  # Q
torque_weight: 100.0  # R
state_limit: [2.0943951023931953, 2.8797932657906435, 10.0, 10.0]  # (120 deg, 165 deg, rad/s)
torque_limit_nm: 3.0
n_knots: 20
min_time_step_s: 0.1
max_time_step_s: 0.8
zero_initial_torque: true
hold_initial_guess_duration: true
ladder_spacing_m: 0.34
bar_clearance_m: 0.01
damping: false
