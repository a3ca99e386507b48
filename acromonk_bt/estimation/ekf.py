"""An EKF fusing the link_2 IMU and the elbow encoder into the pinned x = [q1, q2, dq1, dq2].

The process model is the pinned rigid-body dynamics of the current support (``RobotModel``
with its URDF damping) driven by the commanded torque, integrated with RK4 over each
frame's time step; its Jacobian comes from Pinocchio's analytic derivatives. Measurements,
in pinned coordinates: link_2's angle and rate from the IMU (the same yaw-free extraction
as ``ImuPassThrough``), the elbow's angle and rate from the encoder. A support switch maps
the state with ``model.switch_support`` and the covariance with that map's Jacobian.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from filterpy.kalman import ExtendedKalmanFilter

from acromonk_bt.backend import SensorFrame
from acromonk_bt.estimation.imu import ImuPassThrough
from acromonk_bt.model import RobotModel, Support, motor_sign, switch_support, wrap_angle

# d(switch_support)/dx: q1' = q1 + q2 + pi, q2' = -q2, dq1' = dq1 + dq2, dq2' = -dq2
_SWITCH_JACOBIAN = np.array(
    [[1.0, 1.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 1.0], [0.0, 0.0, 0.0, -1.0]]
)


@dataclass(frozen=True)
class EkfNoise:
    """Noise the filter assumes: standard deviations in SI units.

    Measurement noise, assumed (no datasheet numbers): IMU attitude 0.01 rad in the plane,
    gyro 0.03 rad/s, encoder 0.002 rad, its velocity estimate 0.05 rad/s. Process noise is
    white joint acceleration standing for what the pinned model leaves out: torque error and
    friction on the elbow, the hook rocking in its groove and the second bar's contact
    (double support) on the shoulder. Chosen by sweeping it (tests/test_ekf.py scenarios,
    noisy MuJoCo): the shoulder value matters, the elbow's hardly. Over a forward_5x run,
    shoulder 1 / 2 / 5 rad/s^2 gives dq1 RMS 0.21 / 0.089 / 0.10 rad/s (too little trusts
    the pinned model through catches, where it is wrong); on one free BF swing 0.046 / - /
    0.060; on the authors' log the q1 distance to the raw IMU is 0.010 / 0.009 / 0.007 rad.
    """

    imu_angle_rad: float = 0.01
    imu_rate_rad_s: float = 0.03
    elbow_pos_rad: float = 0.002
    elbow_vel_rad_s: float = 0.05
    shoulder_accel_rad_s2: float = 5.0
    elbow_accel_rad_s2: float = 10.0
    initial_angle_rad: float = 0.05
    initial_rate_rad_s: float = 0.2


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


class ImuEncoderEkf:
    """EKF behind the ``Estimator`` interface: ``reset(frame, support)``, ``update(...)``.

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
            kf.P = _SWITCH_JACOBIAN @ kf.P @ _SWITCH_JACOBIAN.T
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
            kf.Q = _white_acceleration_q(h, n.shoulder_accel_rad_s2, n.elbow_accel_rad_s2)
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


def _white_acceleration_q(dt_s: float, shoulder_std: float, elbow_std: float) -> np.ndarray:
    """Discrete process noise of white joint accelerations (spectral densities std^2)."""
    Q = np.zeros((4, 4))
    for joint, std in ((0, shoulder_std), (1, elbow_std)):
        s2 = std**2
        Q[joint, joint] = s2 * dt_s**3 / 3.0
        Q[joint, joint + 2] = Q[joint + 2, joint] = s2 * dt_s**2 / 2.0
        Q[joint + 2, joint + 2] = s2 * dt_s
    return Q
