# ZB: from hanging at rest (Z) to B, the swing hook at the bar behind (the backward recovery).
# The authors' settings (hyperparameters_ZB.txt; paper Table II, Sec. III-C; kept in
# authors/ZB.yaml), except where a comment says why the MuJoCo contact scene needs otherwise
# (as for FB, trajectories/FB.yaml).
behavior: ZB
x0: [0.0, 0.0, 0.0, 0.0]  # hanging at rest in the pinned model (kept for reference)
# Where the scene's robot comes to rest in Z (the recovery waits until it has settled): the
# groove is not the pinned pivot, so the arm hangs tilted ((0.107, -0.069) on hook_1,
# (0.111, -0.077) on hook_2, after 3 s at rest). Both arms are planned from there.
x0_by_support:
  hook_1: [0.107, -0.069, 0.0, 0.0]
  hook_2: [0.111, -0.077, 0.0, 0.0]
# xf: as FB's (trajectories/FB.yaml), where BC seats the hook: coming onto the bar behind
# from behind, moving forward. Planned to FB's hook_1 xf (groove 20 mm behind and 5 mm above
# the bar, 1.5 m/s forward), hook_1's ZB ended 10 mm low in every seed (tvlqr) and BC missed;
# it aims 15 mm above: IK (-0.36, 0.015), dq = J^-1 (1.5, 0). The authors' xf (groove 7 mm
# behind, 13 mm above, forward-up at 1 m/s) is outside what BC seats in the scene.
xf: [-0.5876701471158725, -1.9223248748898298, 2.73153851163827, -5.809697473883127]
# hook_2: to that xf its path goes over the bar behind (as FB's did), and, warm-started from
# hook_1's plan (5 mm shell clearance), it seated in 0 of 10 seeds (tvlqr); it takes FB's
# hook_2 xf (from below: 1.5 m/s forward, 0.3 m/s up, aimed 25 mm above the bar). Aimed 15,
# 30, 35 mm above (same velocity, warm start and 5 mm), ZB from 3 s at rest landed 0, 5, 4 of
# 10 seeds (tvlqr) against 8 of 10 at 25 mm; 45 mm was infeasible. The shoulder ends 0.09-0.11 rad
# ahead of the plan at its end (-0.53 against -0.62 rad at 25 mm, -0.54 against -0.65 at 35).
xf_by_support:
  hook_2: [-0.616436148246299, -1.920173981808217, 1.7449553210766664, -5.72450461412492]
# hook_2 from its rest: from the straight lines IPOPT stopped at its iteration limit
# (guesses 0.5/2 s, 1 s, 2 s, 3 s). The pinned coordinates mean the same geometry on both
# arms, so hook_2 starts from hook_1's plan (its path swings up from below the bar behind):
# the full problem then converges in 77 iterations. (The relaxed stage from that plan
# reached the iteration limit when polished.) Plan hook_1 first.
initial_guess_plan_by_support:
  hook_2: ZB.hook_1.yaml
time_weight: 50.0  # as FB and ZF: reach the bar behind in as few swings as the torque allows
initial_guess_durations_s: [0.5, 2.0]  # as ZF; the cheaper solve is kept
state_weight_diag: [0.0, 0.0, 1.0, 1.0]  # Q
torque_weight: 100.0  # R
state_limit: [2.0943951023931953, 2.8797932657906435, 10.0, 10.0]  # (120 deg, 165 deg, rad/s)
torque_limit_nm: 3.0
n_knots: 40  # as BF/ZF/FB: 20 knots leave large dynamics residuals
# The authors' interval bounds: T >= 3.9 s (the plans are 3.90 / 4.16 s, not the authors' 2.41 s).
# Measured (issue 16): with T free in 1.5-8 s (min/max_duration_s) and the authors' own plan
# (their ZB_traj.csv, its ends moved onto x0 and xf) as the start with IPOPT's warm-start
# options, both arms converged: hook_1 2.623 s, hook_2 2.977 s (peaks 1.75 / 1.92 N m, the
# shell 9 mm off at every 1 kHz sample). Flown from 3 s at rest in Z (tvlqr, seeds 0-9, as
# test_the_backward_recovery_lands_from_rest_in_z) hook_2's landed 10/10, hook_1's 8/10
# (seeds 6 and 9: the swing ends within 0.007 rad of the plan and BC does not seat it),
# where these plans land 10/10 on either arm; hook_1 aimed 25 mm above (as hook_2) landed
# 0/10, planned with time_weight 150 (2.481 s) 0/10. So ZB keeps these bounds until a faster
# plan lands as these do. (backward_3x with the fast ZB: pd 9/10, tvlqr 10/10, as these.)
min_time_step_s: 0.1
max_time_step_s: 0.8
zero_initial_torque: true
hold_initial_guess_duration: false  # T free from the start, as BF (time_weight > 0)
ladder_spacing_m: 0.34
bar_clearance_m: 0.01
damping: true  # the scene has the URDF's damping
# The whole hook shell 9 mm off the bars (BF: 5 mm; capped at what x0 and xf have: hook_2's
# xf shell is 9.6 mm off the bar behind, hook_1's 13.6 mm). At 5 mm hook_2's swing hook met
# the bar behind 0.06 s before the plan's end (shoulder -0.60 against the plan's -0.67 rad,
# backward_3x --controller pd --seed 6) and BC seated it from 3 s at rest in 8 of 10 seeds
# (tvlqr); at 9 mm in 10 of 10. hook_1's plan barely changes (cost 451.1 at both).
hook_clearance_m: 0.009
