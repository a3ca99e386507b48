"""IMU readings at the hardware edge: the pi3hat's attitude reply, rotated into the URDF frame.

The board may sit on link_2 turned against the URDF ``imu`` frame; ``mounting_rpy_deg``
(the board frame in the ``imu`` frame) undoes that once, here, for every reading.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin


@dataclass(frozen=True)
class ImuReading:
    """One IMU sample in the URDF ``imu`` frame (attitude: that frame in the world frame):
    arrays from the board, a ``SensorFrame``'s tuples from the virtual robot."""

    gyro_rad_s: np.ndarray | tuple[float, ...]
    accel_m_s2: np.ndarray | tuple[float, ...]
    attitude_wxyz: np.ndarray | tuple[float, ...]

    def frame_vectors(self) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
        """(gyro, accel, attitude) as a ``SensorFrame`` holds them: tuples of floats."""
        return (
            tuple(np.asarray(self.gyro_rad_s, dtype=float).tolist()),
            tuple(np.asarray(self.accel_m_s2, dtype=float).tolist()),
            tuple(np.asarray(self.attitude_wxyz, dtype=float).tolist()),
        )


def mounting_rotation(mounting_rpy_deg: tuple[float, float, float]) -> np.ndarray:
    """R_imu_board: the board's axes in the URDF ``imu`` frame."""
    return pin.rpy.rpyToMatrix(*np.radians(mounting_rpy_deg))


def to_imu_frame(reading: ImuReading, r_imu_board: np.ndarray) -> ImuReading:
    """Express a board-frame reading in the URDF ``imu`` frame."""
    w, x, y, z = (float(v) for v in reading.attitude_wxyz)
    r_world_board = pin.Quaternion(w, x, y, z).normalized().toRotationMatrix()
    q = pin.Quaternion(r_world_board @ r_imu_board.T)
    return ImuReading(
        gyro_rad_s=r_imu_board @ np.asarray(reading.gyro_rad_s, dtype=float),
        accel_m_s2=r_imu_board @ np.asarray(reading.accel_m_s2, dtype=float),
        attitude_wxyz=np.array([q.w, q.x, q.y, q.z]),
    )


# The pi3hat's attitude reference frame has +x forward, +y right, +z down (mjbots pi3hat
# reference, "orientation"); the project's world has z up. Turning by pi about x maps one
# to the other (yaw stays arbitrary, which every consumer here tolerates).
_R_WORLD_ARS = pin.utils.rotate("x", math.pi)


class Pi3HatImu:
    """The pi3hat's attitude reference system, read in the same SPI cycle as the CAN frames.

    ``moteus_pi3hat.Pi3HatRouter.cycle(..., request_attitude=True)`` adds a result with
    ``id == -1`` carrying ``attitude`` (the board in the z-down reference frame),
    ``rate_dps`` and ``accel_mps2`` (board frame). The attitude is returned in the z-up world.
    """

    request_attitude = True

    def read(self, cycle_results: list) -> ImuReading | None:
        for result in cycle_results:
            if getattr(result, "id", None) != -1 or not hasattr(result, "attitude"):
                continue
            att, rate, acc = result.attitude, result.rate_dps, result.accel_mps2
            r_ars_board = pin.Quaternion(att.w, att.x, att.y, att.z).normalized()
            q = pin.Quaternion(_R_WORLD_ARS @ r_ars_board.toRotationMatrix())
            return ImuReading(
                gyro_rad_s=np.radians([rate.x, rate.y, rate.z]),
                accel_m_s2=np.array([acc.x, acc.y, acc.z], dtype=float),
                attitude_wxyz=np.array([q.w, q.x, q.y, q.z]),
            )
        return None


class NoImu:
    """No IMU configured (a bench with only the motor): every reading is missing."""

    request_attitude = False

    def read(self, cycle_results: list) -> ImuReading | None:
        return None


def imu_is_finite(reading: ImuReading) -> bool:
    """False for a reading with NaN or infinite values (a glitching sensor)."""
    values = np.concatenate([reading.gyro_rad_s, reading.accel_m_s2, reading.attitude_wxyz])
    return bool(np.all(np.isfinite(values))) and not math.isclose(
        float(np.linalg.norm(reading.attitude_wxyz)), 0.0
    )
