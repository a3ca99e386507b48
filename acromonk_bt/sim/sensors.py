"""The robot's sensors as the hardware has them: the qdd100's encoder and torque estimate,
and the pi3hat IMU on link_2, each with its own noise, bias and sample rate."""

from __future__ import annotations

import math
from collections.abc import Sequence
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


def _rotate_about_x(
    quat_wxyz: Sequence[float], angle_rad: float
) -> tuple[float, float, float, float]:
    """World-frame rotation by ``angle_rad`` about x applied to ``quat_wxyz``: the product
    (cos a/2, sin a/2, 0, 0) * q written out (``mju_mulQuat``'s terms without its zeros)."""
    if angle_rad == 0.0:
        w, x, y, z = quat_wxyz
        return (w, x, y, z)
    c, s = math.cos(0.5 * angle_rad), math.sin(0.5 * angle_rad)
    w, x, y, z = quat_wxyz
    return (c * w - s * x, c * x + s * w, c * y - s * z, c * z + s * y)


class _Channel:
    """Sample-and-hold of one noisy channel of ``size`` values (plain floats)."""

    def __init__(self, noise: ChannelNoise, size: int) -> None:
        self.noise = noise
        self.size = size
        self.ideal = noise.std == 0.0 and noise.bias == 0.0 and noise.rate_hz is None
        self.draws = size if noise.std > 0.0 else 0  # normal draws per fresh sample
        self.value = [0.0] * size
        self.next_sample_s = 0.0

    def reset(self) -> None:
        self.value = [0.0] * self.size
        self.next_sample_s = 0.0

    def due(self, time_s: float) -> bool:
        """Whether a fresh sample is taken at ``time_s`` (and, if so, the next one's time)."""
        if self.noise.rate_hz is None:
            return True
        if time_s < self.next_sample_s - 1e-9:
            return False
        self.next_sample_s = time_s + 1.0 / self.noise.rate_hz
        return True

    def errors(self, z: list[float]) -> list[float]:
        """bias + std * z for this sample's standard normal draws ``z`` (bias alone: none)."""
        bias, std = self.noise.bias, self.noise.std
        if not self.draws:
            return [bias] * self.size
        return [bias + std * v for v in z]


# ticks of noise drawn with one ``standard_normal`` call when the suite owns the stream
_BLOCK_TICKS = 300


# ``SensorFrame(...)`` runs the class's ``__new__``, a Python function (for the defaults);
# ``tuple.__new__(SensorFrame, every field)`` is what its ``_make`` does: half the cost
_tuple_new = tuple.__new__


class SensorSuite:
    """Turns the MuJoCo state into a ``SensorFrame``; holds the per-channel sample state.

    A tick's noise comes from one ``standard_normal`` call for all the channels due, in
    channel order: the same stream, value for value, as one ``normal(0, std)`` call per
    channel (Generator draws one variate after the other either way), at a fifth of the
    cost. When every channel samples every tick and nothing else draws from ``rng``
    (``owns_rng``), the noise of ``_BLOCK_TICKS`` ticks is drawn at once: still the same
    stream, value for value.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        config: SensorConfig,
        elbow_qpos: int,
        elbow_dof: int,
        actuator: int,
        owns_rng: bool = False,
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
            "attitude": _Channel(config.imu_attitude_rad, 1),  # a turn about x
        }
        self._order = tuple(self._channels.values())
        # when every channel samples every tick (no rate_hz, the usual case), one vector
        # [pos, vel, torque, gyro (3), accel (3), attitude turn] takes the noise at once
        self._every_tick = all(ch.noise.rate_hz is None for ch in self._order)
        bias = [ch.noise.bias for ch in self._order for _ in range(ch.size)]
        std = np.array([ch.noise.std for ch in self._order for _ in range(ch.size)])
        self._bias = np.array(bias)
        self._drawn = np.flatnonzero(std > 0.0)
        self._drawn_bias, self._drawn_std = self._bias[self._drawn], std[self._drawn]
        self._turns = not self._channels["attitude"].ideal
        gyro, accel, quat = (self._adr[name] for name in ("imu_gyro", "imu_accel", "imu_quat"))
        if (accel, quat) != (gyro + 3, gyro + 6):  # the Scene adds them one after the other
            raise ValueError(
                f"the IMU's sensors must follow each other: gyro {gyro}, accel {accel}, "
                f"quaternion {quat}"
            )
        self._imu = slice(gyro, gyro + 10)  # gyro, accel, quaternion
        self._data: mujoco.MjData | None = None
        self._block_ticks = _BLOCK_TICKS if owns_rng else 1
        # per tick: pos, vel, torque, gyro (3), accel (3), attitude turn
        self._errors: list[list[float]] = []
        self._next = 0

    def reset(self) -> None:
        """Forget every held sample and any noise drawn ahead (the stream is reseeded)."""
        for channel in self._channels.values():
            channel.reset()
        self._errors, self._next = [], 0

    def read(self, data: mujoco.MjData, rng: np.random.Generator) -> SensorFrame:
        """Sample every channel that is due at ``data.time``.

        Encoder readings are of the current state; the IMU's and the torque estimate are
        those MuJoCo computed at the start of the last physics step (one step of latency,
        0.83 ms at 300 Hz control), which spares a second forward pass per tick.
        """
        if not self._every_tick:
            return self._read_held(data, rng)
        # every channel samples every tick: truth + (bias + std * z) per value, the errors
        # of _block_ticks ticks drawn ahead (the same values as one vector per tick); all
        # on floats (the same IEEE additions numpy's arrays made, without the arrays)
        k = self._next
        if k == len(self._errors):
            self._draw(rng)
            k = 0
        self._next = k + 1
        pos_e, vel_e, torque_e, gx_e, gy_e, gz_e, ax_e, ay_e, az_e, turn_rad = self._errors[k]
        if data is not self._data:  # MjData's arrays stay where they are: look them up once
            self._bind(data)
        gx, gy, gz, ax, ay, az, w, x, y, z = self._imu_truth.tolist()
        attitude = (w, x, y, z)
        if self._turns:
            attitude = _rotate_about_x(attitude, turn_rad)
        return _tuple_new(
            SensorFrame,
            (
                data.time,
                self._qpos[self._elbow_qpos] + pos_e,
                self._qvel[self._elbow_dof] + vel_e,
                self._actuator_force[self._actuator] + torque_e,
                (gx + gx_e, gy + gy_e, gz + gz_e),
                (ax + ax_e, ay + ay_e, az + az_e),
                attitude,
                0,  # motor_fault
                True,  # valid
            ),
        )

    def _read_held(self, data: mujoco.MjData, rng: np.random.Generator) -> SensorFrame:
        """``read`` when some channel samples slower than the control rate and holds."""
        t = float(data.time)
        sd = data.sensordata
        gyro, accel, quat = self._adr["imu_gyro"], self._adr["imu_accel"], self._adr["imu_quat"]
        truth = (
            [float(data.qpos[self._elbow_qpos])],
            [float(data.qvel[self._elbow_dof])],
            [float(data.actuator_force[self._actuator])],
            sd[gyro : gyro + 3].tolist(),
            sd[accel : accel + 3].tolist(),
            None,
        )
        fresh = [not ch.ideal and ch.due(t) for ch in self._order]
        n = sum(ch.draws for ch, f in zip(self._order, fresh, strict=True) if f)
        z = rng.standard_normal(n).tolist() if n else []
        used = 0
        values: list[list[float]] = []
        for ch, f, true in zip(self._order, fresh, truth, strict=True):
            if f:
                errors = ch.errors(z[used : used + ch.draws])
                used += ch.draws
                if true is None:  # the attitude: its error is a turn about x
                    ch.value = list(_rotate_about_x(sd[quat : quat + 4].tolist(), errors[0]))
                else:
                    ch.value = [v + e for v, e in zip(true, errors, strict=True)]
            if ch.ideal:
                values.append(true if true is not None else sd[quat : quat + 4].tolist())
            else:
                values.append(ch.value)
        pos, vel, torque, gyro_v, accel_v, attitude = values
        return SensorFrame(
            time_s=t,
            elbow_pos_rad=pos[0],
            elbow_vel_rad_s=vel[0],
            elbow_torque_nm=torque[0],
            imu_gyro_rad_s=tuple(gyro_v),
            imu_accel_m_s2=tuple(accel_v),
            imu_attitude_wxyz=tuple(attitude),
        )

    def _draw(self, rng: np.random.Generator) -> None:
        """The next ``_block_ticks`` ticks of channel errors, bias + std * z, in one call."""
        errors = np.tile(self._bias, (self._block_ticks, 1))
        if self._drawn.size:
            z = rng.standard_normal((self._block_ticks, self._drawn.size))
            errors[:, self._drawn] = self._drawn_bias + self._drawn_std * z
        self._errors, self._next = errors.tolist(), 0

    def _bind(self, data: mujoco.MjData) -> None:
        """Keep the arrays of ``data`` a reading takes its values from: the encoder's and the
        torque's and the IMU's ten values in sensordata, as memoryviews made once (one double
        read through one costs half of numpy's ``item``)."""
        self._data = data
        self._qpos, self._qvel = memoryview(data.qpos), memoryview(data.qvel)
        self._actuator_force = memoryview(data.actuator_force)
        self._imu_truth = memoryview(data.sensordata)[self._imu]
