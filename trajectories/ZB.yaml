# ZB: from hanging at rest (Z) to B, the swing hook at the bar behind (the backward recovery).
# The authors' settings (hyperparameters_ZB.txt; paper Table II, Sec. III-C; kept in
# authors/ZB.yaml), except where a comment says why the MuJoCo contact scene needs otherwise
# (as for FB, trajectories/FB.yaml).
behavior: ZB
x0: [0.0, 0.0, 0.0, 0.0]  # hanging at rest in the pinned model (kept for reference)
# Where the scene's robot comes to rest in Z (the recovery waits until it has settled): the
# groove is not the pinned pivot, so the arm hangs tilted ((0.107, -0.069) on hook_1,
# (0.111, -0.077) on hook_2, after 3 s at rest). hook_1 is planned from there. hook_2 is
# still planned from x0 = 0: from its rest state IPOPT stopped at its iteration limit (guesses
# 0.5/2 s and 3 s), and its ZB ends ~30 mm below the bar behind, where BC misses.
x0_by_support:
  hook_1: [0.107, -0.069, 0.0, 0.0]
# xf: as FB's (trajectories/FB.yaml), where BC seats the hook: coming onto the bar behind
# from behind, moving forward. Planned to FB's hook_1 xf (groove 20 mm behind and 5 mm above
# the bar, 1.5 m/s forward), hook_1's ZB ended 10 mm low in every seed (tvlqr) and BC missed;
# it aims 15 mm above: IK (-0.36, 0.015), dq = J^-1 (1.5, 0). The authors' xf (groove 7 mm
# behind, 13 mm above, forward-up at 1 m/s) is outside what BC seats in the scene.
xf: [-0.5876701471158725, -1.9223248748898298, 2.73153851163827, -5.809697473883127]
# hook_2: to that xf its path goes over the bar behind (as FB's did); it takes FB's hook_2 xf
# (from below: 1.5 m/s forward, 0.3 m/s up, aimed 25 mm above the bar).
xf_by_support:
  hook_2: [-0.616436148246299, -1.920173981808217, 1.7449553210766664, -5.72450461412492]
time_weight: 50.0  # as FB and ZF: reach the bar behind in as few swings as the torque allows
initial_guess_durations_s: [0.5, 2.0]  # as ZF; the cheaper solve is kept
state_weight_diag: [0.0, 0.0, 1.0, 1.0]  # Q
torque_weight: 100.0  # R
state_limit: [2.0943951023931953, 2.8797932657906435, 10.0, 10.0]  # (120 deg, 165 deg, rad/s)
torque_limit_nm: 3.0
n_knots: 40  # as BF/ZF/FB: 20 knots leave large dynamics residuals
min_time_step_s: 0.1
max_time_step_s: 0.8
zero_initial_torque: true
hold_initial_guess_duration: false  # T free from the start, as BF (time_weight > 0)
ladder_spacing_m: 0.34
bar_clearance_m: 0.01
damping: true  # the scene has the URDF's damping
hook_clearance_m: 0.005  # the whole hook shell 5 mm off the bars, as BF
