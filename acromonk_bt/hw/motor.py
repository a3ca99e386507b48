"""The qdd100 at the hardware edge: units, sign and the moteus commands the backend sends.

The moteus speaks revolutions, rev/s and N m of its output shaft, in the direction its
encoder counts. The rest of the project speaks radians in the motor convention of
``SensorFrame`` (arm 2 relative to arm 1, anticlockwise seen from +x). ``MotorConvention``
is the one place that converts between the two; the virtual moteus uses it too, so a
mounting sign cannot be applied twice.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import moteus

REV_TO_RAD = 2.0 * math.pi

# The moteus fault codes (docs/reference.md, "fault" register), for one-line messages.
FAULT_NAMES = {
    32: "calibration fault",
    33: "motor driver fault",
    34: "over voltage",
    35: "encoder fault",
    36: "motor not configured",
    37: "pwm cycle overrun",
    38: "over temperature",
    39: "outside position limit",
    40: "under voltage",
    41: "config changed",
    42: "theta invalid",
    43: "position invalid",
    44: "driver enable fault",
    45: "stop position deprecated",
    46: "timing violation",
    47: "bemf feedforward no accel",
    48: "invalid limits",
}


def fault_name(code: int) -> str:
    """``"33 (motor driver fault)"``: the code with its moteus meaning."""
    return f"{code} ({FAULT_NAMES.get(code, 'unknown fault')})"


@dataclass(frozen=True)
class MotorConvention:
    """Revolutions <-> radians and the mounting sign, both ways.

    ``direction`` is +1 when the moteus counts positive for arm 2 turning anticlockwise
    relative to arm 1 (seen from +x), -1 when it is mounted the other way round.
    """

    direction: int = 1

    def __post_init__(self) -> None:
        if self.direction not in (1, -1):
            raise ValueError(f"direction must be +1 or -1, not {self.direction}")

    def elbow_rad(self, position_rev: float) -> float:
        return self.direction * REV_TO_RAD * position_rev

    def elbow_rad_s(self, velocity_rev_s: float) -> float:
        return self.direction * REV_TO_RAD * velocity_rev_s

    def elbow_nm(self, motor_torque_nm: float) -> float:
        return self.direction * motor_torque_nm

    def motor_rev(self, elbow_rad: float) -> float:
        return self.direction * elbow_rad / REV_TO_RAD

    def motor_rev_s(self, elbow_rad_s: float) -> float:
        return self.direction * elbow_rad_s / REV_TO_RAD

    def motor_nm(self, elbow_torque_nm: float) -> float:
        return self.direction * elbow_torque_nm


def make_torque_command(
    controller: moteus.Controller,
    convention: MotorConvention,
    torque_nm: float,
    maximum_torque_nm: float,
    watchdog_timeout_s: float,
) -> moteus.Command:
    """Pure torque control: position mode with kp = kd = 0 and a feed-forward torque.

    ``position`` and ``velocity`` are NaN ("hold nothing"), so with both gain scales at
    zero the moteus applies exactly ``torque_nm`` (limited by ``maximum_torque_nm``), and
    drops to TIMEOUT mode by itself if no command follows within ``watchdog_timeout_s``.
    """
    return controller.make_position(
        position=math.nan,
        velocity=math.nan,
        feedforward_torque=convention.motor_nm(torque_nm),
        kp_scale=0.0,
        kd_scale=0.0,
        maximum_torque=maximum_torque_nm,
        watchdog_timeout=watchdog_timeout_s,
        query=True,
    )
