"""The EKF as it first shipped: filterpy's ExtendedKalmanFilter with Pinocchio's ABA
derivatives for the Jacobian, kept as the reference ``ekf.ImuEncoderEkf`` (the same filter on
plain numpy, about ten times faster) is tested and benchmarked against.

Same model, noise and equations as ``ImuEncoderEkf``: RK4 prediction of the damped pinned
dynamics, F = I + A h + (A h)^2 / 2, white-acceleration Q, Joseph-form update.
"""

from __future__ import annotations

import math

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter

from acromonk_bt.backend import SensorFrame
from acromonk_bt.estimation.ekf import SWITCH_JACOBIAN, EkfNoise, white_acceleration_q
from acromonk_bt.estimation.imu import ImuPassThrough
from acromonk_bt.model import RobotModel, Support, motor_sign, switch_support, wrap_angle


class _PinnedEkf(ExtendedKalmanFilter):
    """filterpy's EKF with the nonlinear prediction of the pinned dynamics."""

    def __init__(self, model: RobotModel) -> None:
        super().__init__(dim_x=4, dim_z=4)
        self.robot = model
        self.support = Support.HOOK_1
        self.dt_s = 0.0
        self.x = np.zeros(4)

    def predict_x(self, u: float = 0.0) -> None:
        pinned = self.robot.pinned(self.support)
        h = self.dt_s
        x = self.x
        k1 = pinned.f(x, u)
        k2 = pinned.f(x + 0.5 * h * k1, u)
        k3 = pinned.f(x + 0.5 * h * k2, u)
        k4 = pinned.f(x + h * k3, u)
        x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        x[0] = wrap_angle(float(x[0]))
        self.x = x


class FilterpyEkf:
    """The reference EKF, behind the same ``Estimator`` interface as ``ImuEncoderEkf``.

    A sensor group with non-finite values (an IMU dropout, a missing reply) is left out of
    that update; a frame with ``valid`` False only predicts. Long steps (> ``max_step_s``)
    are integrated in pieces.
    """

    def __init__(
        self,
        model: RobotModel | None = None,
        noise: EkfNoise | None = None,
        max_step_s: float = 0.005,
    ) -> None:
        self.robot = model if model is not None else RobotModel(damping=True)
        self.noise = noise if noise is not None else EkfNoise()
        self.max_step_s = float(max_step_s)
        self._imu = ImuPassThrough(self.robot)
        self._kf = _PinnedEkf(self.robot)
        self._time_s = 0.0

    @property
    def x(self) -> np.ndarray:
        return np.array(self._kf.x, dtype=float)

    @property
    def covariance(self) -> np.ndarray:
        return np.array(self._kf.P, dtype=float)

    def reset(self, frame: SensorFrame, support: Support) -> np.ndarray:
        """Start at the pass-through estimate of ``frame`` with the initial uncertainty."""
        support = Support(support)
        x0 = self._imu.estimate(frame, support)
        if not np.all(np.isfinite(x0)):
            raise ValueError("the EKF needs a first frame with finite IMU and encoder values")
        n = self.noise
        self._kf.support = support
        self._kf.x = x0
        self._kf.P = np.diag([n.initial_angle_rad**2] * 2 + [n.initial_rate_rad_s**2] * 2)
        self._time_s = float(frame.time_s)
        return self.x

    def update(self, frame: SensorFrame, support: Support, torque_nm: float) -> np.ndarray:
        """Predict to ``frame.time_s`` with ``torque_nm`` (pinned u), switch support, correct."""
        support = Support(support)
        kf = self._kf
        if support is not kf.support:
            kf.x, kf.support = switch_support(kf.x, kf.support)
            kf.P = SWITCH_JACOBIAN @ kf.P @ SWITCH_JACOBIAN.T
        self._predict(float(frame.time_s) - self._time_s, float(torque_nm))
        self._time_s = float(frame.time_s)
        if frame.valid:
            self._correct(frame, support)
        return self.x

    def _predict(self, dt_s: float, u: float) -> None:
        if dt_s <= 0.0:
            return
        kf, n = self._kf, self.noise
        pieces = max(1, math.ceil(dt_s / self.max_step_s - 1e-9))
        h = dt_s / pieces
        for _ in range(pieces):
            A, _ = kf.robot.pinned(kf.support).linearize(kf.x, u)
            Ah = A * h
            kf.F = np.eye(4) + Ah + 0.5 * Ah @ Ah
            kf.Q = white_acceleration_q(h, n.shoulder_accel_rad_s2, n.elbow_accel_rad_s2)
            kf.dt_s = h
            kf.predict(u)

    def _correct(self, frame: SensorFrame, support: Support) -> None:
        n = self.noise
        sign = motor_sign(support)
        rows: list[np.ndarray] = []
        values: list[float] = []
        stds: list[float] = []
        angle_rows: list[int] = []
        offsets: list[float] = []
        encoder = np.array([sign * frame.elbow_pos_rad, sign * frame.elbow_vel_rad_s])
        if np.all(np.isfinite(encoder)):
            rows += [np.array([0.0, 1.0, 0.0, 0.0]), np.array([0.0, 0.0, 0.0, 1.0])]
            values += list(encoder)
            stds += [n.elbow_pos_rad, n.elbow_vel_rad_s]
            offsets += [0.0, 0.0]
        imu_values = np.concatenate([frame.imu_attitude_wxyz, frame.imu_gyro_rad_s])
        if np.all(np.isfinite(imu_values)):
            theta, omega = self._imu.link_2_angle(frame)
            # hook_1: link_2 is the swing arm, theta = q1 + q2; hook_2: theta = q1 - pi
            if support is Support.HOOK_1:
                angle_row, rate_row, offset = [1.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 1.0], 0.0
            else:
                angle_row, rate_row, offset = [1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], -math.pi
            angle_rows.append(len(values))
            rows += [np.array(angle_row), np.array(rate_row)]
            values += [theta, omega]
            stds += [n.imu_angle_rad, n.imu_rate_rad_s]
            offsets += [offset, 0.0]
        if not rows:
            return
        H = np.vstack(rows)
        z = np.array(values)
        c = np.array(offsets)

        def residual(measured: np.ndarray, predicted: np.ndarray) -> np.ndarray:
            y = measured - predicted
            for i in angle_rows:
                y[i] = wrap_angle(float(y[i]))
            return y

        self._kf.update(
            z,
            lambda _x: H,
            lambda x: H @ x + c,
            R=np.diag(np.square(stds)),
            residual=residual,
        )
        self._kf.x[0] = wrap_angle(float(self._kf.x[0]))
