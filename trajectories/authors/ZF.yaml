# ZF exactly as the authors configured it (hyperparameters_ZF.txt; paper Table II, Sec. III-C):
# the benchmark anchor (N = 20, no damping, the authors' xf). The shipped plans come from
# ../ZF.yaml, changed where the contact scene needs it (each change says why there).
behavior: ZF
x0: [0.0, 0.0, 0.0, 0.0]  # hanging at rest
xf: [0.6806784082777885, 1.9198621771937625, -3.0, -2.5]  # (39 deg, 110 deg, -3, -2.5)
time_weight: 50.0  # W: reach the bar ahead quickly
initial_guess_durations_s: [0.5]  # the authors' guess; T free from the start
state_weight_diag: [0.0, 0.0, 1.0, 1.0]  # Q
torque_weight: 100.0  # R
state_limit: [2.0943951023931953, 2.8797932657906435, 10.0, 10.0]  # (120 deg, 165 deg, rad/s)
torque_limit_nm: 3.0
n_knots: 20
min_time_step_s: 0.1
max_time_step_s: 0.8
zero_initial_torque: true
hold_initial_guess_duration: false
ladder_spacing_m: 0.34
bar_clearance_m: 0.01
damping: false
