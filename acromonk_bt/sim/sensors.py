"""The robot's sensors as the hardware has them: the qdd100's encoder and torque estimate,
and the pi3hat IMU on link_2, each with its own noise, bias and sample rate."""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from acromonk_bt.backend import SensorFrame


@dataclass(frozen=True)
class ChannelNoise:
    """One sensor channel: ``reading = truth + bias + N(0, std^2)``, sampled at ``rate_hz``.

    Units are the channel's own (rad, rad/s, N m, m/s^2). ``rate_hz = None`` samples at every
    control tick; a slower channel holds its last sample in between.
    """

    std: float = 0.0
    bias: float = 0.0
    rate_hz: float | None = None

    def __post_init__(self) -> None:
        if self.std < 0.0:
            raise ValueError(f"noise std {self.std} is negative")
        if self.rate_hz is not None and self.rate_hz <= 0.0:
            raise ValueError(f"sensor rate {self.rate_hz} Hz is not positive")


@dataclass(frozen=True)
class SensorConfig:
    """Noise of every channel; all zero (ideal sensors) by default.

    ``imu_attitude_rad`` perturbs the attitude estimate by a rotation about the rotation
    axis (x) of ``bias + N(0, std^2)`` radians: the only attitude error a planar robot sees.
    """

    elbow_pos_rad: ChannelNoise = field(default_factory=ChannelNoise)
    elbow_vel_rad_s: ChannelNoise = field(default_factory=ChannelNoise)
    elbow_torque_nm: ChannelNoise = field(default_factory=ChannelNoise)
    imu_gyro_rad_s: ChannelNoise = field(default_factory=ChannelNoise)
    imu_accel_m_s2: ChannelNoise = field(default_factory=ChannelNoise)
    imu_attitude_rad: ChannelNoise = field(default_factory=ChannelNoise)


def realistic_sensors() -> SensorConfig:
    """The default noise of a simulated run, so that seeds differ as runs on the robot do.

    One set of assumptions for the whole project: the values the EKF assumes
    (estimation/ekf.py; no datasheet gives them): encoder 0.002 rad (a few counts of the
    qdd100's 14-bit encoder plus backlash) and its velocity estimate 0.05 rad/s, gyro
    0.03 rad/s, the pi3hat's attitude estimate 0.01 rad in the plane; and torque estimate
    0.05 N m (the qdd100 estimates it from phase current), accelerometer 0.1 m/s^2.
    """
    return SensorConfig(
        elbow_pos_rad=ChannelNoise(std=0.002),
        elbow_vel_rad_s=ChannelNoise(std=0.05),
        elbow_torque_nm=ChannelNoise(std=0.05),
        imu_gyro_rad_s=ChannelNoise(std=0.03),
        imu_accel_m_s2=ChannelNoise(std=0.1),
        imu_attitude_rad=ChannelNoise(std=0.01),
    )


def _rotate_about_x(quat_wxyz: np.ndarray, angle_rad: float) -> np.ndarray:
    """World-frame rotation by ``angle_rad`` about x applied to ``quat_wxyz``."""
    if angle_rad == 0.0:
        return quat_wxyz
    half = 0.5 * angle_rad
    turn = np.array([np.cos(half), np.sin(half), 0.0, 0.0])
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, turn, quat_wxyz)
    return out


class _Channel:
    """Sample-and-hold of one noisy channel of ``size`` values."""

    def __init__(self, noise: ChannelNoise, size: int) -> None:
        self.noise = noise
        self.size = size
        self.ideal = noise.std == 0.0 and noise.bias == 0.0 and noise.rate_hz is None
        self.value = np.zeros(size)
        self.next_sample_s = 0.0

    def reset(self) -> None:
        self.value = np.zeros(self.size)
        self.next_sample_s = 0.0

    def _due(self, time_s: float) -> bool:
        if self.noise.rate_hz is None:
            return True
        if time_s < self.next_sample_s - 1e-9:
            return False
        self.next_sample_s = time_s + 1.0 / self.noise.rate_hz
        return True

    def _error(self, rng: np.random.Generator, size: int) -> np.ndarray:
        """bias + white noise, shape (size,)."""
        if self.noise.std == 0.0:
            return np.full(size, self.noise.bias)
        return self.noise.bias + rng.normal(0.0, self.noise.std, size)

    def sample(self, time_s: float, truth: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """The reading at ``time_s``: a fresh ``truth + error`` when due, else the held one."""
        if self.ideal:
            return np.array(truth, dtype=float)
        if self._due(time_s):
            self.value = np.asarray(truth, dtype=float) + self._error(rng, self.size)
        return self.value.copy()

    def sample_scalar(self, time_s: float, truth: float, rng: np.random.Generator) -> float:
        """``sample`` for a one-value channel, as a float."""
        if self.ideal:
            return float(truth)
        if self._due(time_s):
            self.value = np.array([truth]) + self._error(rng, 1)
        return float(self.value[0])

    def sample_attitude(
        self, time_s: float, quat_wxyz: np.ndarray, rng: np.random.Generator
    ) -> np.ndarray:
        """Like ``sample`` for a quaternion, the error being a turn about x."""
        if self.ideal:
            return np.array(quat_wxyz, dtype=float)
        if self._due(time_s):
            error = float(self._error(rng, 1)[0])
            self.value = _rotate_about_x(np.array(quat_wxyz, dtype=float), error)
        return self.value.copy()


class SensorSuite:
    """Turns the MuJoCo state into a ``SensorFrame``; holds the per-channel sample state."""

    def __init__(
        self,
        model: mujoco.MjModel,
        config: SensorConfig,
        elbow_qpos: int,
        elbow_dof: int,
        actuator: int,
    ) -> None:
        self.config = config
        self._elbow_qpos, self._elbow_dof, self._actuator = elbow_qpos, elbow_dof, actuator
        self._adr = {
            name: int(model.sensor_adr[model.sensor(name).id])
            for name in ("imu_gyro", "imu_accel", "imu_quat")
        }
        self._channels = {
            "elbow_pos": _Channel(config.elbow_pos_rad, 1),
            "elbow_vel": _Channel(config.elbow_vel_rad_s, 1),
            "elbow_torque": _Channel(config.elbow_torque_nm, 1),
            "gyro": _Channel(config.imu_gyro_rad_s, 3),
            "accel": _Channel(config.imu_accel_m_s2, 3),
            "attitude": _Channel(config.imu_attitude_rad, 4),
        }

    def reset(self) -> None:
        for channel in self._channels.values():
            channel.reset()

    def read(self, data: mujoco.MjData, rng: np.random.Generator) -> SensorFrame:
        """Sample every channel that is due at ``data.time``.

        Encoder readings are of the current state; the IMU's and the torque estimate are
        those MuJoCo computed at the start of the last physics step (one step of latency,
        0.83 ms at 300 Hz control), which spares a second forward pass per tick.
        """
        t = float(data.time)
        ch = self._channels
        sd = data.sensordata
        gyro, accel, quat = self._adr["imu_gyro"], self._adr["imu_accel"], self._adr["imu_quat"]
        return SensorFrame(
            time_s=t,
            elbow_pos_rad=ch["elbow_pos"].sample_scalar(t, data.qpos[self._elbow_qpos], rng),
            elbow_vel_rad_s=ch["elbow_vel"].sample_scalar(t, data.qvel[self._elbow_dof], rng),
            elbow_torque_nm=ch["elbow_torque"].sample_scalar(
                t, data.actuator_force[self._actuator], rng
            ),
            imu_gyro_rad_s=ch["gyro"].sample(t, sd[gyro : gyro + 3], rng),
            imu_accel_m_s2=ch["accel"].sample(t, sd[accel : accel + 3], rng),
            imu_attitude_wxyz=ch["attitude"].sample_attitude(t, sd[quat : quat + 4], rng),
        )
