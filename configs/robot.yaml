# The AcroMonk as built: Raspberry Pi 4 + pi3hat, qdd100 (moteus id 1) on CAN port JC1,
# the pi3hat IMU on link_2. Rate as in the authors' runs (about 300 Hz).
bus:
  transport: pi3hat
  pi3hat_bus: 1
motor:
  id: 1
  direction: 1
  torque_limit_nm: 3.5       # the paper's runs peak at 3.5 N m (Table IV)
  abort_torque_nm: 8.0       # a request beyond this is a controller bug: stop
  velocity_limit_rad_s: 20.0
  velocity_noise_rad_s: 0.05   # the moteus velocity estimate's white noise (the EKF's figure)
  watchdog_timeout_s: 0.02   # six missed ticks at 300 Hz and the moteus stops by itself
imu:
  source: pi3hat
  mounting_rpy_deg: [0.0, 0.0, 0.0]
  gyro_noise_rad_s: 0.03       # per axis (the EKF's figure)
  rest_rate_limit_rad_s: 0.05  # the authors' pre-start condition
  max_missing_readings: 1
control:
  rate_hz: 300.0
  deadline_margin_s: 0.002
start:
  rest_window_s: 0.2           # the pre-start rates: RMS over this window against the limit
  pose_tolerance_rad: 0.35
  ladder_spacing_m: 0.34
estop:
  # a normally-closed button from moteus aux2 pin 0 to ground, pin configured as a digital
  # input with pull-up: pressed, or a cut wire, reads 1 and stops the motor
  source: moteus_aux
  aux_port: 2
  pin: 0
  pressed_level: 1
