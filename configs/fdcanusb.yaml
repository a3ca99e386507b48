# A bench setup: the qdd100 on an fdcanusb (SocketCAN gs_usb), no IMU. `acromonk hw check`
# and `acromonk hw zero` work with it; a run refuses to start without an IMU.
bus:
  transport: python-can
  interface: socketcan
  channel: can0
motor:
  id: 1
  direction: 1
  torque_limit_nm: 3.5
  abort_torque_nm: 8.0
  velocity_limit_rad_s: 20.0
  watchdog_timeout_s: 0.02
imu:
  source: none
control:
  rate_hz: 300.0
  deadline_margin_s: 0.002
