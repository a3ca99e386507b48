# The robot's hardware config, pointed at a simulated moteus on a python-can virtual bus.
# `acromonk run --backend hw --hw-config configs/virtual.yaml --controller tvlqr` flies forward_5x
# over the real moteus protocol path end to end; the virtual device's plant (the MuJoCo
# scene) stands in for the robot.
bus:
  transport: python-can
  interface: virtual
  channel: acromonk_virtual
motor:
  id: 1
  direction: 1
  torque_limit_nm: 3.5
  abort_torque_nm: 8.0
  velocity_limit_rad_s: 20.0
  velocity_noise_rad_s: 0.05   # the moteus velocity estimate's white noise (the EKF's figure)
  watchdog_timeout_s: 0.05     # above one period plus the deadline margin
imu:
  source: virtual
  mounting_rpy_deg: [0.0, 0.0, 0.0]
  gyro_noise_rad_s: 0.03       # per axis (the EKF's figure)
  rest_rate_limit_rad_s: 0.05
  max_missing_readings: 1
control:
  rate_hz: 300.0
  # The robot's config uses 2 ms. A desktop that shares its cores with other work wakes
  # the virtual device's thread up to a few ms late (benchmarks/bench_can.py), so the
  # virtual bus tolerates 20 ms; the fault tests check the monitor itself.
  deadline_margin_s: 0.02
  # SCHED_FIFO for the loop and (at 9) the plant where permitted (root, CAP_SYS_NICE,
  # ulimit -r): on a machine busy with other work, normal scheduling delays the loop by
  # tens of ms
  realtime_priority: 10
start:
  rest_window_s: 0.2           # the pre-start rates: RMS over this window against the limit
  # placed at Z (arms straight down) the scene's robot swings about its equilibrium (the
  # free elbow sags to -0.085 rad) for ~9 s before the window's RMS is at rest: a robot just
  # hung on its bar is waited for, as an operator would (B and F are at rest at once)
  rest_timeout_s: 15.0
  pose_tolerance_rad: 0.35
  ladder_spacing_m: 0.34
estop:
  # a normally-closed button from moteus aux2 pin 0 to ground, pin configured as a digital
  # input with pull-up: pressed, or a cut wire, reads 1 and stops the motor
  source: moteus_aux
  aux_port: 2
  pin: 0
  pressed_level: 1
virtual:
  plant: mujoco   # the MuJoCo scene with hooks and ladder; "pinned" for a rigid pendulum
