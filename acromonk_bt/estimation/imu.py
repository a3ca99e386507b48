"""The pinned state from one SensorFrame: elbow encoder for q2, the IMU on link_2 for q1.

link_2's in-plane angle comes from the IMU attitude (yaw-free: only gravity's direction in
the IMU frame is used) and its rate from the gyro about the rotation axis, both through the
IMU frame's placement in the URDF. Then, as on the robot: hanging from hook_1,
``q1 = wrap(theta - q2)``, ``dq1 = omega - dq2``; hanging from hook_2 (link_2 is the
support arm), ``q1 = wrap(theta + pi)``, ``dq1 = omega`` -- consistent with
``model.switch_support``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from acromonk_bt.backend import SensorFrame
from acromonk_bt.model import IMU_FRAME, RobotModel, Support, motor_sign, wrap_angle


class ImuPassThrough:
    """No filtering: every frame gives x directly (the hardware scripts' estimate).

    An invalid frame (``valid`` False or non-finite values) repeats the last estimate.
    """

    def __init__(self, model: RobotModel) -> None:
        pinned = model.pinned(Support.HOOK_1)
        pin.forwardKinematics(pinned.model, pinned.data, np.zeros(2))
        fid = pinned.model.getFrameId(IMU_FRAME)
        # world_R_imu with hook_1 hanging at q = 0: link_2's zero orientation
        self._r0 = pin.updateFramePlacement(pinned.model, pinned.data, fid).rotation.copy()
        self._axis_in_imu = self._r0.T @ np.array([1.0, 0.0, 0.0])
        self._r0_rows = self._r0[1].tolist(), self._r0[2].tolist()
        self._axis = self._axis_in_imu.tolist()
        self._x = np.zeros(4)

    def link_2_angle(self, frame: SensorFrame) -> tuple[float, float]:
        """(theta, omega): link_2's rotation about x from its q = 0 orientation, and its rate.

        Gravity's direction in the IMU frame is minus the third row of world_R_imu, here
        from the quaternion unnormalized (a positive scale, which atan2 ignores); then
        ``r0 @ gravity_in_imu = -(0, sin theta, cos theta)``.
        """
        return self.angle_and_rate(frame.imu_attitude_wxyz, frame.imu_gyro_rad_s)

    def angle_and_rate(
        self, attitude_wxyz: Sequence[float], gyro_rad_s: Sequence[float]
    ) -> tuple[float, float]:
        """``link_2_angle`` of a frame's quaternion and gyro (floats)."""
        w, x, y, z = attitude_wxyz
        row = (2.0 * (x * z - w * y), 2.0 * (y * z + w * x), w * w - x * x - y * y + z * z)
        (a0, a1, a2), (b0, b1, b2) = self._r0_rows
        theta = math.atan2(
            a0 * row[0] + a1 * row[1] + a2 * row[2], b0 * row[0] + b1 * row[1] + b2 * row[2]
        )
        g0, g1, g2 = gyro_rad_s
        e0, e1, e2 = self._axis
        return theta, e0 * g0 + e1 * g1 + e2 * g2

    def estimate(self, frame: SensorFrame, support: Support) -> np.ndarray:
        """x from ``frame`` alone."""
        sign = motor_sign(support)
        q2, dq2 = sign * frame.elbow_pos_rad, sign * frame.elbow_vel_rad_s
        theta, omega = self.link_2_angle(frame)
        if support is Support.HOOK_1:
            return np.array([wrap_angle(theta - q2), q2, omega - dq2, dq2])
        return np.array([wrap_angle(theta + math.pi), q2, omega, dq2])

    def reset(self, frame: SensorFrame, support: Support) -> np.ndarray:
        self._x = np.zeros(4)
        return self.update(frame, support, 0.0)

    def update(self, frame: SensorFrame, support: Support, torque_nm: float) -> np.ndarray:
        x = self.estimate(frame, Support(support)) if frame.valid else self._x
        if np.all(np.isfinite(x)):
            self._x = x
        return self._x.copy()
