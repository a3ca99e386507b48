# FB exactly as the authors configured it (hyperparameters_FB.txt; paper Table II, Sec. III-C):
# N = 20, no damping, the paper's x_FR0 and xf. The shipped plans come from ../FB.yaml,
# changed where the contact scene needs it (each change says why there).
behavior: FB
x0: [0.506588, 2.215851, -0.634777, 4.677687]  # x_FR0, the release state
xf: [-0.5585053606381855, -1.9722220547535925, -0.5, -3.0]  # (-32 deg, -113 deg, -0.5, -3)
time_weight: 0.0
# Held durations: a free T runs to its 1.9 s bound (cost 142); 2.8 s reaches a cheaper
# swing (scan of held durations 2..8 s).
initial_guess_durations_s: [2.8]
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
