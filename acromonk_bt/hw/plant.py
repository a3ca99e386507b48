"""A plant for the virtual moteus: the pinned rigid-body model, integrated in lockstep.

It offers the ``Backend`` interface (apply a motor torque, step one period, read a
``SensorFrame`` with encoder and IMU), so the MuJoCo scene can stand in for it unchanged.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from acromonk_bt.backend import FixedPoint, InitialCondition, SensorFrame
from acromonk_bt.errors import UsageError
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import IMU_FRAME, PinnedModel, RobotModel, Support, motor_sign

GRAVITY_M_S2 = np.array([0.0, 0.0, -9.81])


def hanging_q(pinned: PinnedModel) -> np.ndarray:
    """q where gravity balances on both joints (motor off): the Z fixed point."""
    q = np.zeros(2)
    step_rad = 1e-6
    for _ in range(30):
        g = pinned.gravity(q)
        jac = np.column_stack(
            [(pinned.gravity(q + step_rad * e) - g) / step_rad for e in np.eye(2)]
        )
        q = q - np.linalg.solve(jac, g)
        if np.max(np.abs(g)) < 1e-12:
            break
    return q


def fixed_point_q(
    pinned: PinnedModel, fixed_point: FixedPoint, ladder: Ladder, support_bar: int
) -> np.ndarray:
    """q = [q1, q2] of a fixed point: hanging (Z), swing hook on the bar behind (B) or ahead (F)."""
    if fixed_point is FixedPoint.Z:
        return hanging_q(pinned)
    other = support_bar + (-1 if fixed_point is FixedPoint.B else 1)
    if not (0 <= support_bar < ladder.n_bars and 0 <= other < ladder.n_bars):
        raise UsageError(
            "initial condition",
            f"{fixed_point.value} on bar {support_bar} needs bars {support_bar} and {other}",
            f"the ladder has bars 0..{ladder.n_bars - 1}",
        )
    return pinned.inverse_kinematics(ladder.bar_yz(other) - ladder.bar_yz(support_bar))


def initial_state(pinned: PinnedModel, initial: InitialCondition, ladder: Ladder) -> np.ndarray:
    """The pinned state x a run starts from (at rest for a fixed point)."""
    if initial.x is not None:
        return np.asarray(initial.x, dtype=float)
    assert initial.fixed_point is not None
    q = fixed_point_q(pinned, FixedPoint(initial.fixed_point), ladder, initial.support_bar)
    return np.concatenate([q, [0.0, 0.0]])


def imu_reading(pinned: PinnedModel, x: np.ndarray, ddq: np.ndarray) -> tuple[np.ndarray, ...]:
    """Ideal IMU on the URDF ``imu`` frame: (gyro rad/s, specific force m/s^2, attitude wxyz).

    Attitude is the ``imu`` frame in the (gravity-aligned) world frame; gyro and specific
    force are expressed in the ``imu`` frame, as a strapdown IMU reports them.
    """
    model, data = pinned.model, pinned.data
    q, dq = np.asarray(x[:2], dtype=float), np.asarray(x[2:], dtype=float)
    fid = model.getFrameId(IMU_FRAME)
    pin.forwardKinematics(model, data, q, dq, np.asarray(ddq, dtype=float))
    placement = pin.updateFramePlacement(model, data, fid)
    rotation = placement.rotation
    omega = pin.getFrameVelocity(model, data, fid, pin.LOCAL).angular
    accel_world = pin.getFrameClassicalAcceleration(
        model, data, fid, pin.LOCAL_WORLD_ALIGNED
    ).linear
    specific_force = rotation.T @ (accel_world - GRAVITY_M_S2)
    quat = pin.Quaternion(rotation)
    attitude = np.array([quat.w, quat.x, quat.y, quat.z])
    return np.array(omega), specific_force, attitude


class PinnedPlant:
    """The robot hanging from one hook, no contacts, RK4 in lockstep with ``step()``.

    Args:
        model: the robot (its URDF damping applies).
        control_period_s: how far one ``step()`` advances.
        substeps: RK4 steps per period.
        ladder: the bars that place the fixed points B and F (default: the paper's).
    """

    def __init__(
        self,
        model: RobotModel | None = None,
        control_period_s: float = 1.0 / 300.0,
        substeps: int = 4,
        ladder: Ladder | None = None,
    ) -> None:
        self.robot = model if model is not None else RobotModel(damping=True)
        self.control_period_s = float(control_period_s)
        self._substeps = int(substeps)
        self.ladder = ladder if ladder is not None else Ladder.uniform()
        self.support = Support.HOOK_1
        self._pinned = self.robot.pinned(self.support)
        self.x = np.zeros(4)
        self.time_s = 0.0
        self._torque_nm = 0.0  # motor convention

    def reset(self, initial: InitialCondition, seed: int | None = None) -> SensorFrame:
        self.support = Support(initial.support)
        self._pinned = self.robot.pinned(self.support)
        self.x = initial_state(self._pinned, initial, self.ladder)
        self.time_s = 0.0
        self._torque_nm = 0.0
        return self.read()

    def _f(self, x: np.ndarray) -> np.ndarray:
        return self._pinned.forward_dynamics(x, motor_sign(self.support) * self._torque_nm)

    def apply(self, torque_nm: float) -> None:
        self._torque_nm = float(torque_nm)

    def step(self) -> None:
        h = self.control_period_s / self._substeps
        x = self.x
        for _ in range(self._substeps):
            k1 = self._f(x)
            k2 = self._f(x + 0.5 * h * k1)
            k3 = self._f(x + 0.5 * h * k2)
            k4 = self._f(x + h * k3)
            x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        x[0] = math.remainder(x[0], 2.0 * math.pi)
        self.x = x
        self.time_s += self.control_period_s

    def read(self) -> SensorFrame:
        sign = motor_sign(self.support)
        ddq = self._f(self.x)[2:]
        gyro, accel, attitude = (tuple(v.tolist()) for v in imu_reading(self._pinned, self.x, ddq))
        return SensorFrame(
            time_s=self.time_s,
            elbow_pos_rad=sign * float(self.x[1]),
            elbow_vel_rad_s=sign * float(self.x[3]),
            elbow_torque_nm=self._torque_nm,
            imu_gyro_rad_s=gyro,
            imu_accel_m_s2=accel,
            imu_attitude_wxyz=attitude,
        )

    def close(self) -> None:
        """Nothing to release."""
