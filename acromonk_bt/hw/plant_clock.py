"""How the virtual moteus's plant keeps time: on its own real-time clock in its own process,
or in lockstep with the torque commands (in this process, for tests that compare or inspect).

The real-time plant lives in a child process so that its physics never takes the control
loop's CPU, GIL or deadline: the device answers every frame at once with the plant's latest
published reading, and the plant steps on its own clock whatever the loop does, as a robot
would. python-can's ``virtual`` bus connects buses of one process only, so the device stays
in the loop's process and the plant talks to it through shared memory.
"""

from __future__ import annotations

import contextlib
import math
import multiprocessing
import os
import signal
import time
from dataclasses import dataclass, replace
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from acromonk_bt.backend import Backend, InitialCondition, SensorFrame
from acromonk_bt.hw.plant import PinnedPlant
from acromonk_bt.hw.scheduling import raise_to_realtime
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel

MAX_CATCH_UP_STEPS = 1000  # how far a plant catches up after a stall, at most
_START_TIMEOUT_S = 120.0  # building the scene in a fresh process on a busy machine
_RESET_TIMEOUT_S = 30.0

# The shared block: one SensorFrame, the commanded torque, the clock and the plant's lag.
_FRAME = slice(0, 14)  # time, elbow pos/vel/torque, gyro (3), accel (3), attitude wxyz (4)
_TORQUE, _CLOCK_START, _STEPS, _MAX_LAG = 14, 15, 16, 17
_SHARED_SIZE = 18


class PlantDriver(Protocol):
    """The plant as the virtual moteus drives it."""

    def reset(self, initial: InitialCondition, seed: int | None) -> SensorFrame:
        """Place the robot; it hangs there, motor stopped."""

    def reading(self, torque_commands: int) -> SensorFrame:
        """The reading a frame arriving now gets, after ``torque_commands`` torque commands."""

    def apply(self, elbow_torque_nm: float) -> None:
        """The motor's torque from now on (motor convention)."""

    def release(self) -> None:
        """The first torque command: a plant held where it was placed starts moving."""

    def close(self) -> None:
        """Stop the plant and release what it holds."""


@dataclass(frozen=True)
class PlantSpec:
    """What the plant process builds: ``kind`` ``pinned`` or ``mujoco`` on ``ladder``.

    It runs under SCHED_FIFO at ``realtime_priority`` (0: normal scheduling; from a config,
    one below the loop's: ``acromonk_bt.hw.plant_priority``). The MuJoCo scene's encoder-rate
    and gyro noise are the figures the hardware config gives for the robot's sensors (its
    other channels as ``realistic_sensors``), so the pre-start check's bound and the virtual
    robot agree. The pinned model has ideal sensors.
    """

    kind: str
    ladder: Ladder
    control_rate_hz: float
    urdf_path: Path | None = None
    elbow_vel_noise_rad_s: float = 0.05
    gyro_noise_rad_s: float = 0.03
    realtime_priority: int = 0

    @property
    def held_until_commanded(self) -> bool:
        """The pinned model has no bars: it is held where it was placed (as the bar behind
        holds the robot at B) until the first torque command. The scene's bars hold it."""
        return self.kind == "pinned"

    @property
    def step_s(self) -> float:
        """The plant's own step: one control period, the simulation's integration."""
        return 1.0 / self.control_rate_hz

    def build(self) -> Backend:
        step_s = self.step_s
        if self.kind == "pinned":
            return PinnedPlant(
                RobotModel(self.urdf_path, damping=True),
                control_period_s=step_s,
                ladder=self.ladder,
            )
        from acromonk_bt.sim.backend import SimBackend, SimConfig  # MuJoCo: only when asked
        from acromonk_bt.sim.scene import SceneConfig
        from acromonk_bt.sim.sensors import ChannelNoise, realistic_sensors

        sensors = replace(
            realistic_sensors(),
            elbow_vel_rad_s=ChannelNoise(std=self.elbow_vel_noise_rad_s),
            imu_gyro_rad_s=ChannelNoise(std=self.gyro_noise_rad_s),
        )
        scene = SceneConfig(ladder=self.ladder, urdf_path=self.urdf_path)
        return SimBackend(SimConfig(scene=scene, control_rate_hz=1.0 / step_s, sensors=sensors))


class LockstepPlant:
    """A plant object in this process, stepped one control period per torque command.

    Deterministic: the plant ends where an offline integration with the same torques does,
    and a test can inspect it at any time. Its physics runs in the device's thread.
    """

    def __init__(self, plant: Backend) -> None:
        self.plant = plant
        self._steps = 0
        self._frame: SensorFrame | None = None

    def reset(self, initial: InitialCondition, seed: int | None) -> SensorFrame:
        self._steps = 0
        self._frame = self.plant.reset(initial, seed)
        return self._frame

    def reading(self, torque_commands: int) -> SensorFrame:
        assert self._frame is not None, "reset() first"
        if torque_commands > self._steps:
            for _ in range(min(torque_commands - self._steps, MAX_CATCH_UP_STEPS)):
                self.plant.step()
            self._steps = torque_commands
            self._frame = self.plant.read()
        return self._frame

    def apply(self, elbow_torque_nm: float) -> None:
        self.plant.apply(elbow_torque_nm)

    def release(self) -> None:
        """Nothing is held: the plant moves only with the commands."""

    def close(self) -> None:
        self.plant.close()


def _context() -> Any:
    """A fork server with the plants' imports loaded: a fresh plant process starts in tens of
    ms, and it never forks the loop's process, whose threads (CAN, rerun) fork badly."""
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(["acromonk_bt.hw.plant", "acromonk_bt.sim.backend"])
    return context


class PlantProcess:
    """The plant on its own real-time clock, in a child process.

    Step k of the plant happens at ``clock start + k`` control periods of wall time, under
    the torque commanded last; a plant that falls behind (a busy machine) catches up, at
    most ``MAX_CATCH_UP_STEPS`` at once, and the largest lag is kept (``max_lag_s``). The clock
    starts at ``reset``, or at the first torque command for a plant held until then. Every
    reading is the latest the plant published; nothing here waits for physics.
    """

    def __init__(self, spec: PlantSpec) -> None:
        self.spec = spec
        context = _context()
        self._shared = context.RawArray("d", _SHARED_SIZE)
        self._values = np.frombuffer(self._shared, dtype=np.float64)
        self._lock = context.Lock()
        self._conn, child = context.Pipe()
        self._process = context.Process(
            target=_serve,
            args=(spec, self._shared, self._lock, child),
            name="virtual-plant",
            daemon=True,
        )
        self._process.start()
        child.close()
        self._ready = False
        self._frame: SensorFrame | None = None

    def _reply(self, timeout_s: float, what: str) -> Any:
        """The child's answer; an exception it sends (a bad ladder, a scene error) is raised."""
        if not self._conn.poll(timeout_s):
            raise RuntimeError(f"virtual plant: no answer to {what} within {timeout_s:.0f} s")
        try:
            answer = self._conn.recv()
        except EOFError:
            raise RuntimeError(f"virtual plant: the process ended during {what}") from None
        if isinstance(answer, BaseException):
            raise answer
        return answer

    def reset(self, initial: InitialCondition, seed: int | None) -> SensorFrame:
        if not self._ready:
            self._reply(_START_TIMEOUT_S, "start-up")
            self._ready = True
        self._values[_TORQUE] = 0.0
        self._conn.send((initial, seed))
        self._reply(_RESET_TIMEOUT_S, "reset")
        return self.reading(0)

    def reading(self, torque_commands: int) -> SensorFrame:
        """The latest published reading; while the plant writes one, the one before."""
        if self._lock.acquire(block=False):
            try:
                v = self._values[_FRAME].tolist()
            finally:
                self._lock.release()
            self._frame = SensorFrame(
                time_s=v[0],
                elbow_pos_rad=v[1],
                elbow_vel_rad_s=v[2],
                elbow_torque_nm=v[3],
                imu_gyro_rad_s=tuple(v[4:7]),
                imu_accel_m_s2=tuple(v[7:10]),
                imu_attitude_wxyz=tuple(v[10:14]),
            )
        assert self._frame is not None, "reset() first"
        return self._frame

    def apply(self, elbow_torque_nm: float) -> None:
        self._values[_TORQUE] = float(elbow_torque_nm)

    def release(self) -> None:
        if math.isnan(self._values[_CLOCK_START]):
            self._values[_CLOCK_START] = time.monotonic()

    @property
    def pid(self) -> int | None:
        return self._process.pid

    @property
    def clock_start_s(self) -> float:
        """When step 0 was (``time.monotonic``), NaN while the plant is held."""
        return float(self._values[_CLOCK_START])

    @property
    def steps(self) -> int:
        """Plant steps since the last reset."""
        return int(self._values[_STEPS])

    @property
    def max_lag_s(self) -> float:
        """How far behind its clock the plant fell at worst since the last reset."""
        return float(self._values[_MAX_LAG])

    def close(self) -> None:
        if self._process.is_alive():
            with contextlib.suppress(OSError):  # the process is ending by itself
                self._conn.send(None)
            self._process.join(timeout=2.0)
            if self._process.is_alive():
                self._process.terminate()
                self._process.join(timeout=1.0)
        self._conn.close()


def _publish(values: np.ndarray, lock: Any, frame: SensorFrame) -> None:
    packed = np.concatenate(
        [
            [frame.time_s, frame.elbow_pos_rad, frame.elbow_vel_rad_s, frame.elbow_torque_nm],
            frame.imu_gyro_rad_s,
            frame.imu_accel_m_s2,
            frame.imu_attitude_wxyz,
        ]
    )
    with lock:
        values[_FRAME] = packed


def _serve(spec: PlantSpec, shared: Any, lock: Any, conn: Connection) -> None:
    """The plant process: build the plant, then step it on its own clock and answer resets.

    It leaves the loop's session: Ctrl-C in the terminal is for the loop (which stops the
    motor), and where the kernel shares CPU time out by session (autogroup) the physics is
    not charged to the loop's share, as a robot's physics costs its controller nothing.
    """
    os.setsid()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    raise_to_realtime(spec.realtime_priority, "virtual plant")
    values = np.frombuffer(shared, dtype=np.float64)
    try:
        plant = spec.build()
    except Exception as exc:
        conn.send(exc)
        return
    conn.send("ready")
    period_s = plant.control_period_s
    values[_CLOCK_START] = math.nan
    steps = 0
    placed = False
    while True:
        start_s = float(values[_CLOCK_START])
        if not placed:
            timeout_s: float | None = None  # nothing to step before the first reset
        elif math.isnan(start_s):
            timeout_s = period_s  # held: look for the first torque command every period
        else:
            timeout_s = max(0.0, start_s + (steps + 1) * period_s - time.monotonic())
        if conn.poll(timeout_s):
            try:
                message = conn.recv()
            except EOFError:
                return  # the loop's process is gone
            if message is None:
                plant.close()
                return
            initial, seed = message
            try:
                frame = plant.reset(initial, seed)
            except Exception as exc:
                conn.send(exc)
                continue
            steps, placed = 0, True
            values[_STEPS] = values[_MAX_LAG] = 0.0
            values[_CLOCK_START] = math.nan if spec.held_until_commanded else time.monotonic()
            _publish(values, lock, frame)
            conn.send("placed")
            continue
        if math.isnan(start_s):
            continue
        elapsed_s = time.monotonic() - start_s
        target = math.floor(elapsed_s / period_s)
        if target <= steps:
            continue
        values[_MAX_LAG] = max(values[_MAX_LAG], elapsed_s - (steps + 1) * period_s)
        for _ in range(min(target - steps, MAX_CATCH_UP_STEPS)):
            plant.apply(float(values[_TORQUE]))
            plant.step()
        steps = target  # after a very long stall the plant skips the rest
        values[_STEPS] = steps
        _publish(values, lock, plant.read())
