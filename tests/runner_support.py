"""A contact-free test backend: the pinned model of one support integrated with RK4, with
sensor frames made by Pinocchio the way the robot's sensors see the motion."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from acromonk_bt.backend import FixedPoint, InitialCondition, SensorFrame
from acromonk_bt.control.rollout import rk4_step
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import IMU_FRAME, RobotModel, Support, motor_sign


def sensor_frame(
    model: RobotModel, support: Support, x: np.ndarray, time_s: float, yaw_rad: float = 0.0
) -> SensorFrame:
    """What the encoder and the IMU report for pinned state ``x``; the IMU's attitude
    reference has an arbitrary yaw ``yaw_rad`` (about gravity), as the pi3hat's does."""
    pinned = model.pinned(support)
    fid = pinned.model.getFrameId(IMU_FRAME)
    pin.forwardKinematics(pinned.model, pinned.data, x[:2], x[2:])
    world_r_imu = pin.updateFramePlacement(pinned.model, pinned.data, fid).rotation
    gyro = pin.getFrameVelocity(pinned.model, pinned.data, fid, pin.LOCAL).angular.copy()
    attitude = pin.Quaternion(pin.utils.rotate("z", yaw_rad) @ world_r_imu)
    sign = motor_sign(support)
    return SensorFrame(
        time_s=time_s,
        elbow_pos_rad=sign * float(x[1]),
        elbow_vel_rad_s=sign * float(x[3]),
        elbow_torque_nm=0.0,
        imu_gyro_rad_s=tuple(gyro.tolist()),
        imu_attitude_wxyz=(attitude.w, attitude.x, attitude.y, attitude.z),
    )


class PinnedBackend:
    """The robot hanging from one hook with no bars to touch: dynamics and sensors only.

    ``applied`` keeps every motor torque received; ``interrupt_at_tick`` raises
    KeyboardInterrupt in that ``step`` (a Ctrl-C in the middle of a run).
    """

    def __init__(
        self,
        model: RobotModel,
        ladder: Ladder,
        rate_hz: float = 300.0,
        substeps: int = 4,
        yaw_rad: float = 0.3,
        interrupt_at_tick: int | None = None,
    ) -> None:
        self.model = model
        self.ladder = ladder
        self.control_period_s = 1.0 / rate_hz
        self.substeps = substeps
        self.yaw_rad = yaw_rad
        self.interrupt_at_tick = interrupt_at_tick
        self.applied: list[float] = []
        self.closed = 0
        self.support = Support.HOOK_1
        self.x = np.zeros(4)
        self.time_s = 0.0
        self._torque_nm = 0.0
        self._ticks = 0

    def reset(self, initial: InitialCondition, seed: int | None = None) -> SensorFrame:
        self.support = Support(initial.support)
        if initial.x is not None:
            self.x = np.asarray(initial.x, dtype=float)
        elif initial.fixed_point is FixedPoint.Z:
            self.x = np.zeros(4)
        else:
            other = initial.support_bar + (-1 if initial.fixed_point is FixedPoint.B else 1)
            target = self.ladder.bar_yz(other) - self.ladder.bar_yz(initial.support_bar)
            q = self.model.pinned(self.support).inverse_kinematics(target)
            self.x = np.concatenate([q, np.zeros(2)])
        self.time_s, self._ticks, self._torque_nm = 0.0, 0, 0.0
        return self.read()

    def read(self) -> SensorFrame:
        frame = sensor_frame(self.model, self.support, self.x, self.time_s, self.yaw_rad)
        return frame._replace(elbow_torque_nm=self._torque_nm)

    def apply(self, torque_nm: float) -> None:
        if not math.isfinite(torque_nm):
            raise ValueError(torque_nm)
        self._torque_nm = float(torque_nm)
        self.applied.append(self._torque_nm)

    def step(self) -> None:
        self._ticks += 1
        if self.interrupt_at_tick is not None and self._ticks == self.interrupt_at_tick:
            raise KeyboardInterrupt
        u = motor_sign(self.support) * self._torque_nm
        dt_s = self.control_period_s / self.substeps
        pinned = self.model.pinned(self.support)
        for _ in range(self.substeps):
            self.x = rk4_step(pinned, self.x, u, dt_s)
        self.time_s += self.control_period_s

    def close(self) -> None:
        self._torque_nm = 0.0
        self.closed += 1
