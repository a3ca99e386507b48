"""What stops the motor, whatever the tree asks: the checks and the exception they raise.

The checks are pure functions of one reading or one request, so each is tested alone; the
backend runs them every tick and, when one fails, sends a stop command before raising.
"""

from __future__ import annotations

import math
import signal

import numpy as np
import pinocchio as pin
from moteus.protocol import Mode, Register

from acromonk_bt.backend import BackendStop
from acromonk_bt.hw.motor import fault_name

EXIT_FAULT = 1
EXIT_SIGNAL = {signal.SIGINT: 130, signal.SIGTERM: 143}


class SafetyStop(BackendStop):
    """The hardware backend stopped the motor; ``reason`` is one line, ``exit_code`` non-zero."""

    def __init__(self, reason: str, exit_code: int = EXIT_FAULT) -> None:
        super().__init__(reason, exit_code)


def check_torque_request(torque_nm: float, limit_nm: float, abort_nm: float) -> float:
    """The torque to send: clamped to ``limit_nm``; NaN or beyond ``abort_nm`` is a stop."""
    if not math.isfinite(torque_nm):
        raise SafetyStop(f"torque request {torque_nm} N m is not finite")
    if abs(torque_nm) > abort_nm:
        raise SafetyStop(
            f"torque request {torque_nm:+.2f} N m exceeds the abort threshold {abort_nm:.2f} N m"
        )
    return max(-limit_nm, min(limit_nm, float(torque_nm)))


def check_motor_reply(
    motor_id: int, mode: int, fault: int, expected: Mode, elbow_vel_rad_s: float, vel_limit: float
) -> None:
    """A fault code, a mode other than ``expected`` or an elbow rate beyond the limit: stop."""
    if fault != 0:
        raise SafetyStop(f"motor {motor_id} reports fault {fault_name(int(fault))}")
    if mode != expected:
        name = Mode(mode).name if mode in Mode._value2member_map_ else str(mode)
        raise SafetyStop(f"motor {motor_id} is in mode {name}, expected {expected.name}")
    if not abs(elbow_vel_rad_s) <= vel_limit:
        raise SafetyStop(
            f"elbow rate {elbow_vel_rad_s:+.2f} rad/s exceeds the limit {vel_limit:.2f} rad/s"
        )


def check_estop(values: dict, port: int, pin: int, pressed_level: int) -> None:
    """The e-stop pin of the reply (moteus aux ``port`` GPIO status): pressed or absent: stop."""
    register = Register.AUX1_GPIO_STATUS if port == 1 else Register.AUX2_GPIO_STATUS
    if register not in values:
        raise SafetyStop(f"e-stop input (moteus aux{port} pin {pin}) missing from the reply")
    if (int(values[register]) >> pin) & 1 == pressed_level:
        raise SafetyStop(f"e-stop pressed (moteus aux{port} pin {pin})")


def check_at_rest(gyro_rad_s: np.ndarray, elbow_vel_rad_s: float, limit_rad_s: float) -> None:
    """Pre-start: the robot hangs still (IMU rates and elbow rate under ``limit_rad_s``)."""
    rate = float(np.max(np.abs(gyro_rad_s)))
    if not rate < limit_rad_s:
        raise SafetyStop(
            f"pre-start check: IMU rate {rate:.3f} rad/s is not below {limit_rad_s} rad/s "
            "(wait until the robot hangs still)"
        )
    if not abs(elbow_vel_rad_s) < limit_rad_s:
        raise SafetyStop(
            f"pre-start check: elbow rate {elbow_vel_rad_s:+.3f} rad/s is not below "
            f"{limit_rad_s} rad/s"
        )


def gravity_angle_rad(r_expected: np.ndarray, attitude_wxyz: np.ndarray) -> float:
    """Angle between the expected and the measured down direction in the IMU frame.

    Yaw-free, so it works with the pi3hat's gravity-aligned reference of arbitrary yaw.
    """
    w, x, y, z = (float(v) for v in attitude_wxyz)
    r_measured = pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()
    down = np.array([0.0, 0.0, -1.0])
    cos_angle = float(np.clip((r_expected.T @ down) @ (r_measured.T @ down), -1.0, 1.0))
    return math.acos(cos_angle)
