"""The robot over CAN: the ``Backend`` the runner drives, with the safety layer inside.

moteus is asyncio; this class owns one event loop and runs each CAN cycle to completion
inside ``step()``, so the runner sees the same synchronous interface as the simulation.
Every tick sends one torque command (position mode, kp = kd = 0, watchdog armed) and reads
the reply and the IMU in the same cycle. Any failed check sends a stop command at once,
writes the reason to the tick log and raises ``SafetyStop``; the backend stays stopped.
"""

from __future__ import annotations

import asyncio
import gc
import logging
import math
import signal
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, NoReturn, Protocol

import can
import moteus
import numpy as np
import pinocchio as pin
from moteus import multiplex as mp
from moteus.protocol import Mode, Register

from acromonk_bt.backend import InitialCondition, SensorFrame
from acromonk_bt.errors import UsageError
from acromonk_bt.hw.config import HwConfig, default_ladder
from acromonk_bt.hw.host_steal import StealClock, held_s
from acromonk_bt.hw.imu import (
    ImuReading,
    NoImu,
    Pi3HatImu,
    imu_is_finite,
    mounting_rotation,
    to_imu_frame,
)
from acromonk_bt.hw.motor import MotorConvention, make_torque_command
from acromonk_bt.hw.plant import initial_state
from acromonk_bt.hw.runlog import CanLog
from acromonk_bt.hw.safety import (
    EXIT_SIGNAL,
    SafetyStop,
    check_at_rest,
    check_estop,
    check_motor_reply,
    check_torque_request,
    gravity_angle_rad,
)
from acromonk_bt.hw.scheduling import back_to_normal, process_thread_ids, raise_to_realtime
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import IMU_FRAME, RobotModel, motor_sign, wrap_angle

log = logging.getLogger(__name__)

_PRESTART_TIMEOUT_S = 0.1  # the first query may take a while (routing, bus warm-up)
# a one-shot query (hw check, zero) asks this many times before it reports no reply: one
# frame lost on a busy bus, or a reply late on a loaded machine, is not an absent motor
_QUERY_ATTEMPTS = 3
_STOP_TIMEOUT_S = 0.05
_GIL_SWITCH_INTERVAL_S = 0.0005
# how often the host's steal time is sampled (one read ~30 us), for a deadline stop's reason
_STEAL_SAMPLE_S = 0.1


class ImuSource(Protocol):
    """Where IMU samples come from: the pi3hat reply, the virtual plant, or nowhere."""

    request_attitude: bool

    def read(self, cycle_results: list) -> ImuReading | None:
        """The sample that came with this cycle's results, None when it is missing."""


def make_transport(config: HwConfig) -> Any:
    """The moteus transport the config names; ``moteus_pi3hat`` is imported only for it.

    A bus that cannot be opened is a ``UsageError`` naming the config and the bus.
    """
    bus = config.bus
    if bus.transport == "pi3hat":
        try:
            import moteus_pi3hat  # only on the robot (platform-marked dependency)
        except ImportError:
            raise UsageError(
                config.where,
                "bus.transport = pi3hat, but moteus_pi3hat is not installed",
                "it installs on the robot's Raspberry Pi; elsewhere use python-can",
            ) from None
        return moteus_pi3hat.Pi3HatRouter(servo_bus_map={bus.pi3hat_bus: [config.motor.id]})
    try:
        device = moteus.PythonCanDevice(interface=bus.interface, channel=bus.channel)
    except (OSError, ImportError, ValueError, can.CanError) as exc:
        raise UsageError(
            config.where,
            f"cannot open python-can {bus.interface} {bus.channel} ({exc})",
            "is the adapter plugged in and the interface up (ip link set can0 up)?",
        ) from None
    return moteus.Transport([device])


def _query_resolution(config: HwConfig) -> moteus.QueryResolution:
    """moteus' default query, plus the aux GPIO port that carries the e-stop."""
    resolution = moteus.QueryResolution()
    if config.estop.source == "moteus_aux":
        if config.estop.aux_port == 1:
            resolution.aux1_gpio = mp.INT8
        else:
            resolution.aux2_gpio = mp.INT8
    return resolution


def make_imu(config: HwConfig) -> ImuSource:
    """The IMU source for a robot config (the virtual one comes with its device)."""
    if config.imu.source == "pi3hat":
        return Pi3HatImu()
    if config.imu.source == "none":
        return NoImu()
    raise ValueError("imu.source = virtual: pass the VirtualImu of the device")


class HwBackend:
    """The qdd100 through ``moteus.Controller`` plus the IMU, at ``config.control.rate_hz``.

    Args:
        config: validated hardware config.
        transport: a moteus transport (default: built from ``config.bus``).
        imu: the IMU source (default: built from ``config.imu``).
        model: the robot, for the pre-start pose check.
        ladder: the bars, for the pre-start pose check (default: ``start.ladder_spacing_m``).
        log_path: the tick log (CSV), None for none.
        placer: on the virtual bus, puts the simulated robot at the initial condition.
        on_close: called once after the motor is stopped and the transport closed.
    """

    def __init__(
        self,
        config: HwConfig,
        *,
        transport: Any = None,
        imu: ImuSource | None = None,
        model: RobotModel | None = None,
        ladder: Ladder | None = None,
        log_path: str | Path | None = None,
        placer: Callable[[InitialCondition, int | None], object] | None = None,
        on_close: Callable[[], None] | None = None,
    ) -> None:
        self.config = config
        self.control_period_s = config.control.period_s
        # the torque computed from a reply goes out with the next tick's frame (one CAN
        # cycle per tick, as the authors' loop): it takes effect one period after the reading
        self.actuation_delay_s = self.control_period_s
        self.convention = MotorConvention(config.motor.direction)
        self.robot = model if model is not None else RobotModel()
        self.ladder = ladder if ladder is not None else default_ladder(config)
        self._loop = asyncio.new_event_loop()
        threads_before = process_thread_ids()
        self._transport = transport if transport is not None else make_transport(config)
        # the transport's native threads (a pi3hat router's), raised with the loop
        self._transport_threads = tuple(process_thread_ids() - threads_before)
        self._imu = imu if imu is not None else make_imu(config)
        self._r_imu_board = mounting_rotation(config.imu.mounting_rpy_deg)
        self._controller = moteus.Controller(
            id=config.motor.id,
            query_resolution=_query_resolution(config),
            transport=self._transport,
        )
        self._log = CanLog(log_path)
        self._placer = placer
        self._on_close = on_close
        self._frame: SensorFrame | None = None
        self._failure: SafetyStop | None = None
        self._signal: int | None = None
        self._estop_reason: str | None = None
        self._old_handlers: dict[int, Any] = {}
        self._closed = False
        self._realtime = False
        self._switch_interval_s: float | None = None
        self._tick = 0
        self._start_s = 0.0
        self._next_tick_s = 0.0
        self._missing_imu = 0
        self._torque_request_nm = 0.0
        self._torque_sent_nm = 0.0
        self._steal = StealClock()
        self._steal_every = max(1, round(_STEAL_SAMPLE_S / self.control_period_s))
        self._steal_mark: tuple[float, ...] | None = None
        self._steal_mark_s = 0.0

    # Backend --------------------------------------------------------------------------------
    def reset(self, initial: InitialCondition, seed: int | None = None) -> SensorFrame:
        """Stop the motor, check the robot hangs still where the first node expects it."""
        self._install_signal_handlers()
        if not self._realtime:  # threads started from here on (python-can's) inherit it
            self._realtime = raise_to_realtime(
                self.config.control.realtime_priority, "hw loop", self._loop_thread_ids()
            )
        # Everything allocated so far leaves the garbage collector's view: a full collection
        # over a large heap stalls a tick by tens of ms; the run's own garbage stays collected.
        gc.freeze()
        # Another thread holding the GIL (the recorder's) hands it over after this long
        # instead of Python's 5 ms, when the loop wants it.
        if self._switch_interval_s is None:
            self._switch_interval_s = sys.getswitchinterval()
            sys.setswitchinterval(_GIL_SWITCH_INTERVAL_S)
        if self._placer is not None:
            self._placer(initial, seed)
        self._failure = None
        self._tick, self._missing_imu = 0, 0
        self._torque_request_nm = self._torque_sent_nm = 0.0
        self._start_s = time.monotonic()
        frames, values = self._wait_for_rest()
        frame = frames[-1]
        self._guard(lambda: self._check_pose(initial, frame))
        self._frame = frame
        self._log_tick(frame, values, 0.0, 0.0, event="reset")
        self._mark_steal()
        self._next_tick_s = time.monotonic() + self.control_period_s
        return frame

    def _wait_for_rest(self) -> tuple[list[SensorFrame], dict[int, Any]]:
        """Windows of samples one after another until one shows the robot at rest (a robot
        just hung on its bar settles); after ``start.rest_timeout_s`` the last refusal stops."""
        start, imu, motor = self.config.start, self.config.imu, self.config.motor
        windows = max(1, math.floor(start.rest_timeout_s / start.rest_window_s + 1e-9))
        refusal = ""
        for _ in range(windows):
            frames, values = self._watch_at_rest()
            try:
                check_at_rest(
                    np.array([f.imu_gyro_rad_s for f in frames]),
                    np.array([f.elbow_vel_rad_s for f in frames]),
                    imu.rest_rate_limit_rad_s,
                    imu.gyro_noise_rad_s,
                    motor.velocity_noise_rad_s,
                    frames[-1].time_s - frames[0].time_s + self.control_period_s,
                )
            except SafetyStop as stop:
                refusal = stop.reason
                continue
            return frames, values
        self._fail(
            f"{refusal}, still after {start.rest_timeout_s:g} s (wait until the robot hangs still)"
        )

    def _watch_at_rest(self) -> tuple[list[SensorFrame], dict[int, Any]]:
        """``start.rest_window_s`` of stop commands with a query, one per control period:
        the motor stays stopped, the frames show whether the robot hangs still. Returns the
        frames and the last reply's registers."""
        motor_id = self.config.motor.id
        no_reply = f"pre-start check: no reply from motor {motor_id} on {self.bus_name}"
        count = max(1, round(self.config.start.rest_window_s / self.control_period_s))
        frames: list[SensorFrame] = []
        next_s = time.monotonic()
        for _ in range(count):
            time.sleep(max(0.0, next_s - time.monotonic()))
            next_s += self.control_period_s
            try:
                results = self._run(
                    self._cycle(self._controller.make_stop(query=True)), _PRESTART_TIMEOUT_S
                )
            except TimeoutError:
                self._fail(no_reply)
            values = self._reply_values(results)
            if values is None:
                self._fail(no_reply)
            imu = self._imu_reading(results)
            if imu is None:
                self._fail(
                    f"pre-start check: no IMU reading (imu.source = {self.config.imu.source})"
                )
            frame = self._make_frame(values, imu)
            self._guard(
                check_motor_reply,
                motor_id,
                int(values.get(Register.MODE, -1)),
                int(values.get(Register.FAULT, 0)),
                Mode.STOPPED,
                frame.elbow_vel_rad_s,
                math.inf,
            )
            self._check_estop_input(values)
            frames.append(frame)
        return frames, values

    def read(self) -> SensorFrame:
        if self._frame is None:
            raise RuntimeError("read() before reset()")
        return self._frame

    def apply(self, torque_nm: float) -> None:
        """Clamp and store the torque for the next ``step``; zero is accepted even stopped."""
        if torque_nm == 0.0 and (self._failure is not None or self._closed):
            return
        self._raise_if_stopped()
        self._check_signal()
        motor = self.config.motor
        self._torque_request_nm = float(torque_nm)
        self._torque_sent_nm = self._guard(
            lambda: check_torque_request(
                float(torque_nm), motor.torque_limit_nm, motor.abort_torque_nm
            )
        )

    def step(self) -> None:
        """Wait for the next tick, send the torque, read motor and IMU, check everything."""
        if self._frame is None:
            raise RuntimeError("step() before reset()")
        self._raise_if_stopped()
        self._check_signal()
        margin_s = self.config.control.deadline_margin_s
        late_s = time.monotonic() - self._next_tick_s
        if late_s < 0.0:
            time.sleep(-late_s)
            late_s = time.monotonic() - self._next_tick_s  # a sleep can overshoot too
        if late_s > margin_s:
            self._fail(
                f"deadline: tick {self._tick + 1} started {late_s * 1e3:.2f} ms late "
                f"(margin {margin_s * 1e3:.2f} ms)",
                host_hold=True,
            )
        self._check_signal()
        self._tick += 1
        motor = self.config.motor
        command = make_torque_command(
            self._controller,
            self.convention,
            self._torque_sent_nm,
            motor.torque_limit_nm,
            motor.watchdog_timeout_s,
        )
        sent_s = time.monotonic()
        try:
            results = self._run(self._cycle(command), margin_s)
        except TimeoutError:
            self._fail(
                f"deadline: no reply from motor {motor.id} within {margin_s * 1e3:.2f} ms "
                f"(tick {self._tick})",
                host_hold=True,
            )
        cycle_s = time.monotonic() - sent_s
        values = self._reply_values(results)
        if values is None:
            self._fail(f"no reply from motor {motor.id} in tick {self._tick}")
        imu = self._imu_reading(results)
        self._missing_imu = 0 if imu is not None else self._missing_imu + 1
        frame = self._make_frame(values, imu)
        self._frame = frame
        self._log_tick(frame, values, late_s, cycle_s)
        if self._missing_imu > self.config.imu.max_missing_readings:
            self._fail(f"IMU: no reading for {self._missing_imu} consecutive ticks")
        self._check_estop_input(values)
        self._guard(
            lambda: check_motor_reply(
                motor.id,
                int(values.get(Register.MODE, -1)),
                int(values.get(Register.FAULT, 0)),
                Mode.POSITION,
                frame.elbow_vel_rad_s,
                motor.velocity_limit_rad_s,
            )
        )
        if self._tick % self._steal_every == 0:
            self._mark_steal()
        self._next_tick_s += self.control_period_s

    def close(self) -> None:
        """Stop the motor (again), release the bus and the signal handlers; idempotent."""
        if self._closed:
            return
        self._closed = True
        try:
            self._shorten_receive_polls()
            self._send_stop(query=True)  # its reply wakes the receive thread for the new poll
        finally:
            if self._failure is None:
                self._log.row(tick=self._tick, time_s=self._now_s(), event="closed")
            self._log.close()
            self._restore_signal_handlers()
            if self._realtime:
                back_to_normal(self._loop_thread_ids())
            if self._switch_interval_s is not None:
                sys.setswitchinterval(self._switch_interval_s)
            gc.unfreeze()
            self._steal.close()
            close_transport = getattr(self._transport, "close", None)
            if close_transport is not None:  # older Pi3HatRouter versions have none
                close_transport()
            self._loop.close()
            if self._on_close is not None:
                self._on_close()

    @property
    def failure(self) -> SafetyStop | None:
        """The stop that ended the run, if any."""
        return self._failure

    # CAN and IMU ----------------------------------------------------------------------------
    async def _cycle(self, command: moteus.Command) -> list:
        return await self._transport.cycle([command], request_attitude=self._imu.request_attitude)

    def _run(self, coroutine: Any, timeout_s: float) -> Any:
        """Run one CAN exchange to completion; ``TimeoutError`` when ``timeout_s`` passes."""
        try:
            return self._loop.run_until_complete(asyncio.wait_for(coroutine, timeout_s))
        except asyncio.TimeoutError:  # before Python 3.11 not the builtin TimeoutError
            raise TimeoutError(f"no reply within {timeout_s} s") from None

    def query(self) -> tuple[dict[int, Any], ImuReading | None]:
        """One query (no command): motor registers and the IMU sample, for ``hw check``.
        Asked up to ``_QUERY_ATTEMPTS`` times; no registers when the motor never replied."""
        results: list = []
        values = None
        for _ in range(_QUERY_ATTEMPTS):
            try:
                results = self._run(self._cycle(self._controller.make_query()), _PRESTART_TIMEOUT_S)
            except TimeoutError:
                continue
            values = self._reply_values(results)
            if values is not None:
                break
        return values or {}, self._imu_reading(results)

    def set_zero(self) -> float:
        """Make the present elbow angle read zero (moteus "set output exact"); return the old."""
        values, _ = self.query()
        if Register.POSITION not in values:
            self._fail(f"zero: no reply from motor {self.config.motor.id} on {self.bus_name}")
        old_rad = self.convention.elbow_rad(float(values[Register.POSITION]))
        self._run(
            self._transport.cycle([self._controller.make_set_output_exact(position=0.0)]),
            _PRESTART_TIMEOUT_S,
        )
        return old_rad

    def _reply_values(self, results: list) -> dict[int, Any] | None:
        for result in results:
            if getattr(result, "id", None) == self.config.motor.id and hasattr(result, "values"):
                return dict(result.values)
        return None

    def _imu_reading(self, results: list) -> ImuReading | None:
        reading = self._imu.read(results)
        if reading is None or not imu_is_finite(reading):
            return None
        return to_imu_frame(reading, self._r_imu_board)

    def _make_frame(self, values: dict[int, Any], imu: ImuReading | None) -> SensorFrame:
        conv = self.convention
        pos = conv.elbow_rad(float(values.get(Register.POSITION, math.nan)))
        vel = conv.elbow_rad_s(float(values.get(Register.VELOCITY, math.nan)))
        torque = conv.elbow_nm(float(values.get(Register.TORQUE, math.nan)))
        fault = int(values.get(Register.FAULT, 0))
        if imu is None:  # the frame's IMU defaults, marked invalid
            return SensorFrame(self._now_s(), pos, vel, torque, motor_fault=fault, valid=False)
        valid = all(math.isfinite(v) for v in (pos, vel, torque))
        return SensorFrame(self._now_s(), pos, vel, torque, *imu.frame_vectors(), fault, valid)

    # safety ---------------------------------------------------------------------------------
    def _check_pose(self, initial: InitialCondition, frame: SensorFrame) -> None:
        pinned = self.robot.pinned(initial.support)
        x0 = initial_state(pinned, initial, self.ladder)
        tolerance = self.config.start.pose_tolerance_rad
        q2 = motor_sign(initial.support) * frame.elbow_pos_rad
        elbow_error = abs(wrap_angle(q2 - x0[1]))
        if not elbow_error <= tolerance:
            raise SafetyStop(
                f"pre-start check: elbow at {q2:+.3f} rad, the first node expects "
                f"{x0[1]:+.3f} rad (tolerance {tolerance} rad)"
            )
        fid = pinned.model.getFrameId(IMU_FRAME)
        pin.framesForwardKinematics(pinned.model, pinned.data, x0[:2])
        tilt_error = gravity_angle_rad(pinned.data.oMf[fid].rotation, frame.imu_attitude_wxyz)
        if not tilt_error <= tolerance:
            raise SafetyStop(
                f"pre-start check: IMU tilt is {tilt_error:.3f} rad off the first node's pose "
                f"(tolerance {tolerance} rad)"
            )

    def _guard(self, check: Callable[..., Any], *args: Any) -> Any:
        """Run ``check(*args)``; a SafetyStop from it stops the motor first."""
        try:
            return check(*args)
        except SafetyStop as stop:
            self._fail(stop.reason, stop.exit_code)

    def _fail(self, reason: str, exit_code: int = 1, host_hold: bool = False) -> NoReturn:
        """Stop the motor, log the reason, remember it and raise it; with ``host_hold`` (a
        deadline) the reason adds how long the host held the machine's CPUs meanwhile."""
        self._send_stop()
        if host_hold:
            reason += self._host_hold()
        self._failure = SafetyStop(reason, exit_code)
        log.info("safety stop: %s", reason)
        self._log.row(tick=self._tick, time_s=self._now_s(), event=reason)
        raise self._failure

    def _mark_steal(self) -> None:
        self._steal_mark, self._steal_mark_s = self._steal.read(), time.monotonic()

    def _host_hold(self) -> str:
        """The host's steal since the last sample, as a stop reason's tail ("" for none):
        a virtual machine its host stopped, every thread in it with the loop."""
        held = held_s(self._steal_mark, self._steal.read())
        if held <= 0.0:
            return ""
        since_s = time.monotonic() - self._steal_mark_s
        return (
            f"; the host held a CPU of this machine for {held * 1e3:.0f} ms of the last "
            f"{since_s:.2f} s (steal time, /proc/stat)"
        )

    def _send_stop(self, query: bool = False) -> None:
        try:
            command = self._controller.make_stop(query=query)
            self._run(self._transport.cycle([command]), _STOP_TIMEOUT_S)
        except TimeoutError:  # the stop went out; only its reply is missing
            log.warning("stop command sent, no reply within %.2f s", _STOP_TIMEOUT_S)
        except Exception as exc:  # the watchdog still stops the motor
            log.error("could not send the stop command: %s", exc)

    def _loop_thread_ids(self) -> tuple[int, ...]:
        """The threads raised with the loop: every Python thread (they share the GIL: one
        at normal priority, preempted by other work while holding it, stalls the loop for
        as long) and the transport's native threads. Not the process's other native
        threads (a recording's encoders): under SCHED_FIFO at the loop's priority they
        would hold it off a core, and they never hold the GIL."""
        python = (t.native_id for t in threading.enumerate() if t.native_id is not None)
        return tuple(dict.fromkeys((*python, *self._transport_threads)))

    def _shorten_receive_polls(self) -> None:
        """python-can's receive thread polls the bus with a 1 s timeout, so closing it waits
        up to a second; a short poll makes ``close()`` quick (a speed-up only)."""
        devices = getattr(self._transport, "devices", None)
        for device in devices() if callable(devices) else ():
            notifier = getattr(device, "_notifier", None)
            if notifier is not None:
                notifier.timeout = 0.01

    def _raise_if_stopped(self) -> None:
        if self._failure is not None:
            raise self._failure
        if self._closed:
            raise RuntimeError("the hardware backend is closed")

    def estop(self, reason: str = "software e-stop") -> None:
        """Stop at the next ``apply()``/``step()``, from any thread (a UI, a watchdog)."""
        self._estop_reason = reason

    def _check_estop_input(self, values: dict[int, Any]) -> None:
        estop = self.config.estop
        if estop.source == "moteus_aux":
            self._guard(lambda: check_estop(values, estop.aux_port, estop.pin, estop.pressed_level))

    def _check_signal(self) -> None:
        if self._estop_reason is not None:
            reason, self._estop_reason = self._estop_reason, None
            self._fail(reason)
        if self._signal is not None:
            signum, self._signal = self._signal, None
            self._fail(f"interrupted by {signal.Signals(signum).name}", EXIT_SIGNAL[signum])

    def _install_signal_handlers(self) -> None:
        if self._old_handlers or threading.current_thread() is not threading.main_thread():
            return
        for signum in EXIT_SIGNAL:
            self._old_handlers[signum] = signal.signal(signum, self._on_signal)

    def _on_signal(self, signum: int, _frame: object) -> None:
        """The next apply()/step() stops the motor, within one period. A second signal
        while the first is still pending means nobody is ticking: leave now (the moteus
        watchdog stops the motor)."""
        if self._signal is not None:
            self._restore_signal_handlers()
            raise SystemExit(EXIT_SIGNAL[signal.Signals(signum)])
        self._signal = signum

    def _restore_signal_handlers(self) -> None:
        for signum, handler in self._old_handlers.items():
            signal.signal(signum, handler)
        self._old_handlers.clear()

    # bookkeeping ----------------------------------------------------------------------------
    def _now_s(self) -> float:
        return time.monotonic() - self._start_s

    @property
    def bus_name(self) -> str:
        """Where the motor is, for messages: ``virtual acromonk_virtual``, ``pi3hat JC1``."""
        bus = self.config.bus
        if bus.transport == "pi3hat":
            return f"pi3hat JC{bus.pi3hat_bus}"
        return f"{bus.interface} {bus.channel}"

    def _log_tick(
        self,
        frame: SensorFrame,
        values: dict[int, Any],
        late_s: float,
        cycle_s: float,
        event: str = "",
    ) -> None:
        self._log.row(
            tick=self._tick,
            time_s=frame.time_s,
            torque_request_nm=self._torque_request_nm,
            torque_sent_nm=self._torque_sent_nm,
            elbow_pos_rad=frame.elbow_pos_rad,
            elbow_vel_rad_s=frame.elbow_vel_rad_s,
            elbow_torque_nm=frame.elbow_torque_nm,
            mode=int(values.get(Register.MODE, -1)),
            fault=frame.motor_fault,
            imu_gyro_z_rad_s=frame.imu_gyro_rad_s[2],
            valid=int(frame.valid),
            late_s=late_s,
            cycle_s=cycle_s,
            event=event,
        )
