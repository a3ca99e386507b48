"""What stops the motor, whatever the tree asks: the checks and the exception they raise.

The checks are pure functions of one reading or one request, so each is tested alone; the
backend runs them every tick and, when one fails, sends a stop command before raising.
"""

from __future__ import annotations

import math
import signal
from collections.abc import Sequence

import numpy as np
import pinocchio as pin
from moteus.protocol import Mode, Register

from acromonk_bt.backend import BackendStop
from acromonk_bt.hw.motor import fault_name

EXIT_FAULT = 1
EXIT_SIGNAL = {signal.SIGINT: 130, signal.SIGTERM: 143}
# how many standard deviations of the noise's mean square a robot at rest stays under the
# pre-start bound: with chi-square tails, a false refusal well under once in 10^4 starts
REST_NOISE_SIGMAS = 4.0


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


def rest_bound_rad_s(limit_rad_s: float, noise_rad_s: float) -> float:
    """The RMS a rate at the rest limit reads through white sensor noise of std
    ``noise_rad_s``: the mean squares of signal and noise add."""
    return math.hypot(limit_rad_s, noise_rad_s)


def rest_window_needed_s(limit_rad_s: float, noise_rad_s: float, period_s: float) -> float:
    """The shortest window (whole periods) in which a robot at rest stays clear of the bound.

    At rest, the mean square of N noise samples over ``noise_rad_s**2`` is chi-square/N:
    mean 1, standard deviation sqrt(2/N). The bound sits ``limit**2 / noise**2`` above that
    mean; ``REST_NOISE_SIGMAS`` deviations need N >= 2 (sigmas noise**2 / limit**2)**2.
    """
    if noise_rad_s == 0.0:
        return period_s
    ratio = REST_NOISE_SIGMAS * noise_rad_s**2 / limit_rad_s**2
    return max(1, math.ceil(2.0 * ratio**2)) * period_s


def _rest_rms(
    name: str, rates_rad_s: np.ndarray, limit: float, noise: float, window_s: float
) -> None:
    rms = float(np.max(np.sqrt(np.mean(np.square(rates_rad_s), axis=0))))
    bound = rest_bound_rad_s(limit, noise)
    if not rms < bound:
        raise SafetyStop(
            f"pre-start check: {name} {rms:.3f} rad/s RMS over {window_s:.2f} s is not below "
            f"{bound:.3f} rad/s (the {limit} rad/s rest limit through {noise} rad/s of "
            "sensor noise)"
        )


def check_at_rest(
    gyro_rad_s: np.ndarray,
    elbow_vel_rad_s: np.ndarray,
    limit_rad_s: float,
    gyro_noise_rad_s: float,
    elbow_noise_rad_s: float,
    window_s: float,
) -> None:
    """Pre-start: the robot hangs still over a window of samples.

    Each rate's RMS over the window (per IMU axis, shape (N, 3); the elbow, shape (N,)) must
    be below what a rate of ``limit_rad_s`` reads through that sensor's noise. The RMS, not
    the mean: a robot swinging through its turning point in the window has a mean rate
    near zero.
    """
    _rest_rms(
        "IMU rate",
        np.asarray(gyro_rad_s, dtype=float).reshape(-1, 3),
        limit_rad_s,
        gyro_noise_rad_s,
        window_s,
    )
    _rest_rms(
        "elbow rate",
        np.asarray(elbow_vel_rad_s, dtype=float).reshape(-1, 1),
        limit_rad_s,
        elbow_noise_rad_s,
        window_s,
    )


def gravity_angle_rad(r_expected: np.ndarray, attitude_wxyz: Sequence[float]) -> float:
    """Angle between the expected and the measured down direction in the IMU frame.

    Yaw-free, so it works with the pi3hat's gravity-aligned reference of arbitrary yaw.
    """
    w, x, y, z = (float(v) for v in attitude_wxyz)
    r_measured = pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()
    down = np.array([0.0, 0.0, -1.0])
    cos_angle = float(np.clip((r_expected.T @ down) @ (r_measured.T @ down), -1.0, 1.0))
    return math.acos(cos_angle)
