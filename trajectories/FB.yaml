# FB: release from F (swing hook on the bar ahead), swing back to B.
# The authors' settings (hyperparameters_FB.txt; paper Table II, Sec. III-C; kept in
# authors/FB.yaml), except where a comment says why the MuJoCo contact scene needs otherwise.
behavior: FB
x0: [0.506588, 2.215851, -0.634777, 4.677687]  # the paper's x_FR0 (kept for reference)
# The release states our scene measures (FR as RELEASE_PROFILES flies it: -3.5 N m until
# the elbow has opened 0.07 rad, then +3.5 N m; after 1 s at rest in F, EKF, mean ground
# truth of seeds 0-9: acromonk_bt.eval.release.release_state(..., kind="FR")). The kick
# hops the support hook 26-41 mm back and the sustain swings it back in; dq2 comes out at
# 6.1 (hook_1) and 5.4 (hook_2) rad/s on average (the robot's log: 5.8 at the switch; the
# paper's x_FR0: 4.68).
# hook_2 measures (0.6568, 2.1054, 0.2565, 5.4258), but the plan made from it ended with
# the shoulder 0.08 rad behind the plan in every seed (tvlqr, backward_3x seeds 0-2 and
# one backward brachiation seeds 0-1: groove 4-5 mm below the bar behind, BC missed; aiming
# 35 mm above instead of 25 ended 10-15 mm below). The plan made from the release state of
# the earlier -5/+4 N m FR, (0.66, 2.124, 0.102, 8.834), lands from this FR's release
# (one backward brachiation, seeds 0-2: groove 5-6 mm above the bar centre, BC seats), so
# hook_2 keeps that start. The hand-over itself scatters: dq2 5.2-7.7 rad/s in the missions.
x0_by_support:
  hook_1: [0.6547, 2.1056, 0.9983, 6.103]
  hook_2: [0.66, 2.124, 0.102, 8.834]
# xf: the back hook's mouth faces forward in B, so BC lands a hook that comes onto the bar
# behind from behind, moving forward (the authors' xf too: groove 7 mm behind and 13 mm
# above the bar, moving forward-up at 1 m/s). Measured in the scene (start there, BC's
# 0.1 s idle then +0.8 N m for 0.1 s): the hook seats from grooves 15-25 mm behind and 0-10
# mm above the bar centre moving forward at 1.5 m/s, vertical -0.3..+0.3 m/s, on both arms.
# xf: IK with the groove 20 mm behind and 17 mm above, moving forward at 1.5 m/s
# (q = (-0.5934, -1.9220), dq = J^-1 (1.5, 0)). At 5 mm above (hook_1 ended there, 3-10 mm
# above, from the earlier -5/+4 N m FR's release) the release above left hook_1's shoulder
# 0.02-0.04 rad ahead of the plan (tvlqr, seeds 0-1: groove 3-8 mm below the bar centre, BC
# missed); aimed 17 mm above it ends 5-8 mm above (backward_3x, tvlqr, seeds 0 and 8).
xf: [-0.593386864569645, -1.9219806182471542, 2.7081607142228337, -5.808964377425175]
# hook_2: planned to the 5 mm xf, its path went over the bar behind (the arm then hit the bar);
# ending at 1.5 m/s forward and 0.3 m/s up it comes from below, but its shoulder then ended
# 0.06 rad behind the plan in every seed (groove 15 mm below the bar centre instead of 5 mm
# above). So hook_2 aims 25 mm above: IK (-0.36, 0.025), dq = J^-1 (1.5, 0.3).
xf_by_support:
  hook_2: [-0.616436148246299, -1.920173981808217, 1.7449553210766664, -5.72450461412492]
time_weight: 50.0  # as BF: reach the bar behind in as few swings as the torque allows
initial_guess_durations_s: [2.0]
state_weight_diag: [0.0, 0.0, 1.0, 1.0]  # Q
torque_weight: 100.0  # R
state_limit: [2.0943951023931953, 2.8797932657906435, 10.0, 10.0]  # (120 deg, 165 deg, rad/s)
torque_limit_nm: 3.0
n_knots: 40  # as BF: 20 knots leave large dynamics residuals
# The authors' interval bounds: T >= 3.9 s (the plans are 4.21 / 4.10 s, not the authors' 2.57 s).
# Measured (issue 16): with T free in 1.5-8 s (min/max_duration_s) IPOPT stopped at its iteration
# limit from the straight line on both arms (hook_1 T 2.17 s, 376 iterations; hook_2 1.91 s,
# 333). From the authors' own plan (their FB_traj.csv, its ends moved onto x0 and xf) with
# IPOPT's warm-start options both converged, hook_1 2.976 s and hook_2 2.840 s (peaks 1.62 /
# 1.84 N m, the shell clear at every 1 kHz sample), but flown they end with the shoulder
# 0.04-0.055 rad short of the plan (backward_3x tvlqr seed 0) and miss: backward_3x tvlqr seed 0
# needed a recovery, pd seeds 0 and 1 failed, there_and_back seed 1 failed (these plans: 10/10,
# 9/10, 10/10). hook_1 aimed 25 mm above, as hook_2 (2.691 s), failed backward_3x seed 0 with
# both controllers. So FB keeps these bounds until a faster plan lands as these do.
min_time_step_s: 0.1
max_time_step_s: 0.8
zero_initial_torque: true
hold_initial_guess_duration: false  # T free from the start, as BF (time_weight > 0)
ladder_spacing_m: 0.34
bar_clearance_m: 0.01
damping: true  # the scene has the URDF's damping
hook_clearance_m: 0.005  # the whole hook shell 5 mm off the bars, as BF
