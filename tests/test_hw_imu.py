"""IMU readings at the hardware edge: the pi3hat reply, the board mounting, the tilt check."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from acromonk_bt.backend import SensorFrame
from acromonk_bt.estimation.imu import ImuPassThrough
from acromonk_bt.hw.imu import ImuReading, Pi3HatImu, mounting_rotation, to_imu_frame
from acromonk_bt.hw.safety import gravity_angle_rad
from acromonk_bt.model import RobotModel


def _xyz(v) -> SimpleNamespace:
    return SimpleNamespace(x=v[0], y=v[1], z=v[2])


def _pi3hat_result(r_ars_board: np.ndarray, rate_dps, accel) -> SimpleNamespace:
    q = pin.Quaternion(r_ars_board)
    return SimpleNamespace(
        id=-1,
        attitude=SimpleNamespace(w=q.w, x=q.x, y=q.y, z=q.z),
        rate_dps=_xyz(rate_dps),
        accel_mps2=_xyz(accel),
    )


def test_pi3hat_reply_is_read_in_the_z_up_world():
    motor_reply = SimpleNamespace(id=1, values={})
    level = _pi3hat_result(np.eye(3), (0.0, 0.0, 90.0), (0.0, 0.0, -9.81))
    reading = Pi3HatImu().read([motor_reply, level])
    assert reading is not None
    np.testing.assert_allclose(reading.gyro_rad_s, [0.0, 0.0, math.pi / 2])
    w, x, y, z = reading.attitude_wxyz
    r_world_board = pin.Quaternion(w, x, y, z).toRotationMatrix()
    # level in the z-down reference: the board's z axis points down in the z-up world
    np.testing.assert_allclose(r_world_board @ [0, 0, 1], [0, 0, -1], atol=1e-12)
    assert Pi3HatImu().read([motor_reply]) is None


def test_mounting_rotation_is_undone():
    rng = np.random.default_rng(1)
    r_world_imu = pin.utils.rotate("x", 0.7) @ pin.utils.rotate("y", -0.2)
    gyro_imu, accel_imu = rng.normal(size=3), rng.normal(size=3)
    r_imu_board = mounting_rotation((10.0, -30.0, 90.0))
    q_board = pin.Quaternion(r_world_imu @ r_imu_board)
    board = ImuReading(
        gyro_rad_s=r_imu_board.T @ gyro_imu,
        accel_m_s2=r_imu_board.T @ accel_imu,
        attitude_wxyz=np.array([q_board.w, q_board.x, q_board.y, q_board.z]),
    )
    back = to_imu_frame(board, r_imu_board)
    np.testing.assert_allclose(back.gyro_rad_s, gyro_imu, atol=1e-12)
    np.testing.assert_allclose(back.accel_m_s2, accel_imu, atol=1e-12)
    w, x, y, z = back.attitude_wxyz
    np.testing.assert_allclose(
        pin.Quaternion(w, x, y, z).toRotationMatrix(), r_world_imu, atol=1e-12
    )


@pytest.mark.parametrize("yaw_rad", [0.0, 1.3])
def test_tilt_check_measures_the_in_plane_angle_and_ignores_yaw(yaw_rad):
    """A link_2 turned by 0.3 rad reads 0.3 rad off, whatever the IMU's arbitrary yaw."""
    robot = RobotModel()
    pinned = robot.pinned()
    q = np.array([0.2, -0.5])
    fid = pinned.model.getFrameId("imu")
    pin.framesForwardKinematics(pinned.model, pinned.data, q)
    r_expected = pinned.data.oMf[fid].rotation.copy()
    r_measured = pin.utils.rotate("z", yaw_rad) @ pin.utils.rotate("x", 0.3) @ r_expected
    quat = pin.Quaternion(r_measured)
    attitude = np.array([quat.w, quat.x, quat.y, quat.z])
    assert gravity_angle_rad(r_expected, attitude) == pytest.approx(0.3, abs=1e-9)
    theta, _ = ImuPassThrough(robot).link_2_angle(
        SensorFrame(0, 0, 0, 0, imu_attitude_wxyz=tuple(attitude.tolist()))
    )
    assert theta == pytest.approx(q[0] + q[1] + 0.3, abs=1e-9)
