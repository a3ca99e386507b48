"""An EKF fusing the link_2 IMU and the elbow encoder into the pinned x = [q1, q2, dq1, dq2].

The process model is the pinned rigid-body dynamics of the current support (``RobotModel``
with its URDF damping) driven by the commanded torque, integrated with RK4 over each
frame's time step; its Jacobian is analytic (``closed_form``: the 2-DOF model read off
Pinocchio's once, checked against Pinocchio's ABA derivatives in tests/test_closed_form.py).
Measurements, in pinned coordinates: link_2's angle and rate from the IMU (the same
yaw-free extraction as ``ImuPassThrough``), the elbow's angle and rate from the encoder. A
support switch maps the state with ``model.switch_support`` and the covariance with that
map's Jacobian.

The filter is the textbook one (P = F P F^T + Q with F = I + A h + (A h)^2 / 2; a
Joseph-form update, one measurement at a time since R is diagonal) on plain floats and one
4x4 product, a few tens of microseconds per frame; ``ekf_filterpy.FilterpyEkf`` is the same
filter on filterpy and Pinocchio, kept as the reference the tests and bench_tick.py compare
against (tests/test_ekf.py: the two agree to 1e-8 over a mission).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from acromonk_bt.backend import SensorFrame
from acromonk_bt.closed_form import ClosedFormPinned
from acromonk_bt.estimation.imu import ImuPassThrough
from acromonk_bt.model import RobotModel, Support, motor_sign, switch_support, wrap_angle

# d(switch_support)/dx: q1' = q1 + q2 + pi, q2' = -q2, dq1' = dq1 + dq2, dq2' = -dq2
SWITCH_JACOBIAN = np.array(
    [[1.0, 1.0, 0.0, 0.0], [0.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 1.0], [0.0, 0.0, 0.0, -1.0]]
)
_EYE4 = np.eye(4)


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


def white_acceleration_q(dt_s: float, shoulder_std: float, elbow_std: float) -> np.ndarray:
    """Discrete process noise of white joint accelerations (spectral densities std^2)."""
    Q = np.zeros((4, 4))
    for joint, std in ((0, shoulder_std), (1, elbow_std)):
        s2 = std**2
        Q[joint, joint] = s2 * dt_s**3 / 3.0
        Q[joint, joint + 2] = Q[joint + 2, joint] = s2 * dt_s**2 / 2.0
        Q[joint + 2, joint + 2] = s2 * dt_s
    return Q


class _Scalar(NamedTuple):
    """One measured value: z = x[first] (+ x[second]) + ``offset``, variance ``variance``;
    ``angle`` residuals wrap. (A tuple: the update unpacks it, faster than attributes.)"""

    first: int
    second: int | None
    offset: float
    variance: float
    angle: bool


def _measurements(support: Support, encoder: bool, imu: bool, n: EkfNoise) -> tuple[_Scalar, ...]:
    """The scalars of one combination of available sensors, in the order of z."""
    out: list[_Scalar] = []
    if encoder:
        out += [
            _Scalar(1, None, 0.0, n.elbow_pos_rad**2, False),
            _Scalar(3, None, 0.0, n.elbow_vel_rad_s**2, False),
        ]
    if imu:
        # hook_1: link_2 is the swing arm, theta = q1 + q2; hook_2: theta = q1 - pi
        if support is Support.HOOK_1:
            angle, rate, offset = (0, 1), (2, 3), 0.0
        else:
            angle, rate, offset = (0, None), (2, None), -math.pi
        out += [
            _Scalar(*angle, offset, n.imu_angle_rad**2, True),
            _Scalar(*rate, 0.0, n.imu_rate_rad_s**2, False),
        ]
    return tuple(out)


def transition_matrix(
    dynamics: ClosedFormPinned, x: list[float], u: float, h: float
) -> tuple[list[float], float, float]:
    """F = I + A h + (A h)^2 / 2 at ``x``, on floats, its 16 entries row by row: A = [[0, I],
    [L, V]] in 2x2 blocks, so A^2 = [[L, V], [V L, L + V^2]]; and (ddq1, ddq2) at ``x``
    (RK4's first stage), from the same evaluation."""
    (l11, l12, v11, v12), (l21, l22, v21, v22), _, _, ddq1, ddq2 = (
        dynamics.jacobian_and_accelerations(*x, u)
    )
    hh = 0.5 * h * h
    vl11, vl12 = v11 * l11 + v12 * l21, v11 * l12 + v12 * l22
    vl21, vl22 = v21 * l11 + v22 * l21, v21 * l12 + v22 * l22
    vv11, vv12 = v11 * v11 + v12 * v21, v11 * v12 + v12 * v22
    vv21, vv22 = v21 * v11 + v22 * v21, v21 * v12 + v22 * v22
    return (
        [
            1.0 + hh * l11,
            hh * l12,
            h + hh * v11,
            hh * v12,
            hh * l21,
            1.0 + hh * l22,
            hh * v21,
            h + hh * v22,
            h * l11 + hh * vl11,
            h * l12 + hh * vl12,
            1.0 + h * v11 + hh * (l11 + vv11),
            h * v12 + hh * (l12 + vv12),
            h * l21 + hh * vl21,
            h * l22 + hh * vl22,
            h * v21 + hh * (l21 + vv21),
            1.0 + h * v22 + hh * (l22 + vv22),
        ],
        ddq1,
        ddq2,
    )


def rk4_step(
    dynamics: ClosedFormPinned, x: tuple, u: float, h: float, a1: float, b1: float
) -> list[float]:
    """One RK4 step of the pinned dynamics on plain floats; (a1, b1) are the accelerations
    at ``x`` (the first stage, which ``transition_matrix`` has computed)."""
    accel = dynamics.accelerations
    q1, q2, v1, v2 = x
    h2 = 0.5 * h
    a2, b2 = accel(q1 + h2 * v1, q2 + h2 * v2, v1 + h2 * a1, v2 + h2 * b1, u)
    w1, w2 = v1 + h2 * a1, v2 + h2 * b1
    a3, b3 = accel(q1 + h2 * w1, q2 + h2 * w2, v1 + h2 * a2, v2 + h2 * b2, u)
    y1, y2 = v1 + h2 * a2, v2 + h2 * b2
    a4, b4 = accel(q1 + h * y1, q2 + h * y2, v1 + h * a3, v2 + h * b3, u)
    z1, z2 = v1 + h * a3, v2 + h * b3
    h6 = h / 6.0
    return [
        q1 + h6 * (v1 + 2.0 * w1 + 2.0 * y1 + z1),
        q2 + h6 * (v2 + 2.0 * w2 + 2.0 * y2 + z2),
        v1 + h6 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
        v2 + h6 * (b1 + 2.0 * b2 + 2.0 * b3 + b4),
    ]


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
        n = self.noise
        # per support: its dynamics, its measurements by available sensors, the motor sign
        # (looked up once per switch: an Enum key hashes in Python, ~0.3 us a lookup)
        self._per_support = {
            s: (
                ClosedFormPinned(self.robot.pinned(s)),
                {
                    (encoder, imu): _measurements(s, encoder, imu, n)
                    for encoder in (False, True)
                    for imu in (False, True)
                    if encoder or imu
                },
                motor_sign(s),
            )
            for s in Support
        }
        self._q_step = (math.nan, np.zeros((4, 4)))  # (h, Q(h)): the step rarely changes
        self._use(Support.HOOK_1)
        self._x = np.zeros(4)
        self._P = np.eye(4)
        self._time_s = 0.0

    @property
    def x(self) -> np.ndarray:
        return self._x.copy()

    @property
    def covariance(self) -> np.ndarray:
        return self._P.copy()

    def reset(self, frame: SensorFrame, support: Support) -> np.ndarray:
        """Start at the pass-through estimate of ``frame`` with the initial uncertainty."""
        support = Support(support)
        x0 = self._imu.estimate(frame, support)
        if not np.all(np.isfinite(x0)):
            raise ValueError("the EKF needs a first frame with finite IMU and encoder values")
        n = self.noise
        self._use(support)
        self._x = np.asarray(x0, dtype=float)
        self._P = np.diag([n.initial_angle_rad**2] * 2 + [n.initial_rate_rad_s**2] * 2)
        self._time_s = float(frame.time_s)
        return self.x

    def update(self, frame: SensorFrame, support: Support, torque_nm: float) -> np.ndarray:
        """Predict to ``frame.time_s`` with ``torque_nm`` (pinned u), switch support, correct."""
        if support is not self._support:
            support = Support(support)
            if support is not self._support:
                self._x, new_support = switch_support(self._x, self._support)
                self._use(new_support)
                self._P = SWITCH_JACOBIAN @ self._P @ SWITCH_JACOBIAN.T
        time_s = float(frame.time_s)
        self._predict(time_s - self._time_s, float(torque_nm))
        self._time_s = time_s
        if frame.valid:
            self._correct(frame)
        return self._x.copy()

    def _use(self, support: Support) -> None:
        self._support = support
        self._dynamics_now, self._measurement_sets, self._sign = self._per_support[support]

    def _process_noise(self, h: float) -> np.ndarray:
        if h != self._q_step[0]:
            n = self.noise
            self._q_step = (
                h,
                white_acceleration_q(h, n.shoulder_accel_rad_s2, n.elbow_accel_rad_s2),
            )
        return self._q_step[1]

    def _predict(self, dt_s: float, u: float) -> None:
        if dt_s <= 0.0:
            return
        pieces = max(1, math.ceil(dt_s / self.max_step_s - 1e-9))
        h = dt_s / pieces
        dynamics = self._dynamics_now
        Q = self._process_noise(h)
        x, P = self._x.tolist(), self._P
        for _ in range(pieces):
            entries, a1, b1 = transition_matrix(dynamics, x, u, h)
            F = np.array(entries).reshape(4, 4)
            x = rk4_step(dynamics, x, u, h, a1, b1)
            x[0] = wrap_angle(x[0])
            P = F @ P @ F.T + Q
        self._x, self._P = np.array(x), P

    def _correct(self, frame: SensorFrame) -> None:
        """The measurements one at a time (R is diagonal, so this is the batch update): for
        each, the gain k = P h / s and the Joseph form P - k (Ph)^T - (Ph) k^T + s k k^T,
        written out on the 16 entries of P (kept symmetric)."""
        sign = self._sign
        isfinite = math.isfinite
        elbow_pos, elbow_vel = sign * frame.elbow_pos_rad, sign * frame.elbow_vel_rad_s
        encoder = isfinite(elbow_pos) and isfinite(elbow_vel)
        attitude, gyro = frame.imu_attitude_wxyz, frame.imu_gyro_rad_s
        imu = all(map(isfinite, attitude)) and all(map(isfinite, gyro))
        if not (encoder or imu):
            return
        z = [elbow_pos, elbow_vel] if encoder else []
        if imu:
            z += self._imu.angle_and_rate(attitude, gyro)
        x0, x1, x2, x3 = self._x.tolist()
        p = self._P.ravel().tolist()
        for (i, j, offset, variance, angle), z_j in zip(
            self._measurement_sets[encoder, imu], z, strict=True
        ):
            if j is None:
                h0, h1, h2, h3 = p[i], p[4 + i], p[8 + i], p[12 + i]
                predicted = (x0, x1, x2, x3)[i]
                s = (h0, h1, h2, h3)[i]
            else:
                h0, h1, h2, h3 = (
                    p[i] + p[j],
                    p[4 + i] + p[4 + j],
                    p[8 + i] + p[8 + j],
                    p[12 + i] + p[12 + j],
                )
                ph = (h0, h1, h2, h3)
                predicted = (x0, x1, x2, x3)[i] + (x0, x1, x2, x3)[j]
                s = ph[i] + ph[j]
            s += variance
            y = z_j - (predicted + offset)
            if angle:
                y = wrap_angle(y)
            k0, k1, k2, k3 = h0 / s, h1 / s, h2 / s, h3 / s
            x0, x1, x2, x3 = x0 + k0 * y, x1 + k1 * y, x2 + k2 * y, x3 + k3 * y
            # s * k_a * k_b is (s * k_a) * k_b: the products s * k_a are shared
            sk0, sk1, sk2 = s * k0, s * k1, s * k2
            p[0] = p[0] - k0 * h0 - h0 * k0 + sk0 * k0
            p[1] = p[4] = p[1] - k0 * h1 - h0 * k1 + sk0 * k1
            p[2] = p[8] = p[2] - k0 * h2 - h0 * k2 + sk0 * k2
            p[3] = p[12] = p[3] - k0 * h3 - h0 * k3 + sk0 * k3
            p[5] = p[5] - k1 * h1 - h1 * k1 + sk1 * k1
            p[6] = p[9] = p[6] - k1 * h2 - h1 * k2 + sk1 * k2
            p[7] = p[13] = p[7] - k1 * h3 - h1 * k3 + sk1 * k3
            p[10] = p[10] - k2 * h2 - h2 * k2 + sk2 * k2
            p[11] = p[14] = p[11] - k2 * h3 - h2 * k3 + sk2 * k3
            p[15] = p[15] - k3 * h3 - h3 * k3 + s * k3 * k3
        self._x = np.array([wrap_angle(x0), x1, x2, x3])
        self._P = np.array(p).reshape(4, 4)
