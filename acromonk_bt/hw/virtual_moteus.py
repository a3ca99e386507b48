"""A simulated moteus on a python-can virtual bus, for hardware-in-the-loop tests.

It answers moteus register frames, decoded and encoded with the moteus library's own
multiplex code, with the readings of a plant (``plant_clock``: the MuJoCo scene or the
pinned model on its own real-time clock in its own process, or any ``Backend`` in lockstep
with the commands), and serves the plant's IMU through ``VirtualImu``. ``FaultPlan``
injects the failures the safety layer must catch.
"""

from __future__ import annotations

import io
import logging
import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

import can
from moteus import multiplex as mp
from moteus.protocol import Mode, Register, Writer, parse_registers

from acromonk_bt.backend import InitialCondition, SensorFrame
from acromonk_bt.hw.imu import ImuReading
from acromonk_bt.hw.motor import MotorConvention
from acromonk_bt.hw.plant_clock import PlantDriver

log = logging.getLogger(__name__)

# How each register the device reports is scaled on the wire (moteus.protocol.Writer).
_ENCODERS: dict[int, Callable[[Writer, float, int], None]] = {
    Register.MODE: Writer.write_int,
    Register.POSITION: Writer.write_position,
    Register.VELOCITY: Writer.write_velocity,
    Register.TORQUE: Writer.write_torque,
    Register.Q_CURRENT: Writer.write_current,
    Register.D_CURRENT: Writer.write_current,
    Register.ABS_POSITION: Writer.write_position,
    Register.POWER: Writer.write_power,
    Register.MOTOR_TEMPERATURE: Writer.write_temperature,
    Register.TRAJECTORY_COMPLETE: Writer.write_int,
    Register.REZERO_STATE: Writer.write_int,
    Register.VOLTAGE: Writer.write_voltage,
    Register.TEMPERATURE: Writer.write_temperature,
    Register.FAULT: Writer.write_int,
    Register.AUX1_GPIO_STATUS: Writer.write_int,
    Register.AUX2_GPIO_STATUS: Writer.write_int,
}
_READ_ERROR_UNKNOWN_REGISTER = 1
_IDLE_POLL_S = 0.05
_WATCHDOG_RESOLUTION_S = 0.001  # the watchdog fires this soon after it expires
_SUPPLY_V = 24.0
_BOARD_TEMPERATURE_C = 35.0
_QDD100_TORQUE_CONSTANT_NM_A = 0.106 * 6.0  # at the output of its 6:1 planetary stage


@dataclass(frozen=True)
class FaultPlan:
    """Failures to inject, each from the given command count on (None = never).

    Attributes:
        drop_replies_from: stop answering.
        delay_replies_from, reply_delay_s: answer that much late.
        fault_from, fault_code: report mode FAULT with this moteus fault code.
        imu_dropout_from: the IMU stops delivering readings.
        estop_from, estop_gpio: the aux GPIO inputs read ``estop_gpio`` (bit i = pin i).
    """

    drop_replies_from: int | None = None
    delay_replies_from: int | None = None
    reply_delay_s: float = 0.0
    fault_from: int | None = None
    fault_code: int = 33
    imu_dropout_from: int | None = None
    estop_from: int | None = None
    estop_gpio: tuple[int, int] = (0, 0)


def _reached(count: int, start: int | None) -> bool:
    return start is not None and count >= start


class VirtualMoteus:
    """One moteus (id ``motor_id``) on python-can virtual ``channel``, driving ``plant``.

    Every frame is answered at once with the plant's reading for that moment (``reading``:
    the latest a real-time plant published, or a lockstep plant stepped to the commands so
    far). Every frame that writes a mode counts as one command; the first torque command
    releases a plant held where it was placed. Like the firmware it obeys the watchdog: a
    position command not followed by another within its ``watchdog_timeout`` drops to
    TIMEOUT mode (zero torque) until a stop command.
    """

    def __init__(
        self,
        channel: str,
        plant: PlantDriver,
        motor_id: int = 1,
        convention: MotorConvention | None = None,
        faults: FaultPlan | None = None,
    ) -> None:
        self.channel = channel
        self.plant = plant
        self.motor_id = int(motor_id)
        self.convention = convention if convention is not None else MotorConvention()
        self.faults = faults if faults is not None else FaultPlan()
        self.mode = Mode.STOPPED
        self.fault = 0
        self.commands = 0
        self.torque_commands = 0
        self._offset_rev = 0.0
        self._torque_motor_nm = 0.0  # raw moteus direction
        self._watchdog_s = math.inf
        self._last_command_s = time.monotonic()
        self._lock = threading.Lock()
        self._frame: SensorFrame | None = None
        self._sample: SensorFrame | None = None
        self._bus = can.Bus(interface="virtual", channel=channel, receive_own_messages=False)
        self._running = threading.Event()
        self._thread: threading.Thread | None = None

    # plant side ---------------------------------------------------------------------------
    def reset(self, initial: InitialCondition, seed: int | None = None) -> SensorFrame:
        """Place the plant (the robot hangs there, motor stopped)."""
        with self._lock:
            self.mode, self.fault, self.commands = Mode.STOPPED, 0, 0
            self.torque_commands = 0
            self._torque_motor_nm = 0.0
            self._watchdog_s = math.inf
            self._frame = self._sample = self.plant.reset(initial, seed)
            return self._frame

    def latest(self) -> SensorFrame | None:
        """The plant's reading at the last reply: the IMU sample of the same cycle."""
        with self._lock:
            return self._sample

    # bus side -----------------------------------------------------------------------------
    def start(self) -> VirtualMoteus:
        """Answer frames from now on; a plant not placed yet hangs at B on bar 1."""
        if self._frame is None:
            self.reset(InitialCondition())
        self._running.set()
        self._thread = threading.Thread(target=self._serve, name="virtual-moteus", daemon=True)
        self._thread.start()
        return self

    def close(self) -> None:
        self._running.clear()
        if self._thread is not None:
            self._thread.join(timeout=1.0)
            self._thread = None
        self._bus.shutdown()
        self.plant.close()

    def __enter__(self) -> VirtualMoteus:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _serve(self) -> None:
        while self._running.is_set():
            message = self._bus.recv(timeout=self._until_watchdog_s())
            self._check_watchdog()
            if message is None:
                continue
            if (message.arbitration_id & 0x7F) != self.motor_id:
                continue  # addressed to another device
            try:
                self._handle(message)
            except Exception:  # a bad frame must not kill the device thread
                log.exception("virtual moteus: cannot handle frame %s", message.data.hex())

    def _until_watchdog_s(self) -> float:
        """How long the device may wait for a frame: until the watchdog would expire, and
        at most ``_IDLE_POLL_S`` (to notice ``close``)."""
        with self._lock:
            if self.mode != Mode.POSITION:
                return _IDLE_POLL_S
            left_s = self._last_command_s + self._watchdog_s - time.monotonic()
        return min(_IDLE_POLL_S, max(left_s, 0.0) + _WATCHDOG_RESOLUTION_S)

    def _check_watchdog(self) -> None:
        with self._lock:
            overdue = time.monotonic() - self._last_command_s > self._watchdog_s
            if self.mode == Mode.POSITION and overdue:
                self.mode, self._torque_motor_nm = Mode.TIMEOUT, 0.0
                self.plant.apply(0.0)  # from here on, the plant swings freely

    def _handle(self, message: can.Message) -> None:
        parsed = parse_registers(bytes(message.data))
        with self._lock:
            self._frame = self.plant.reading(self.torque_commands)
            command = Register.MODE in parsed.command
            if command:
                self.commands += 1
                self._last_command_s = time.monotonic()
            self._apply_writes(parsed.command)
            if command:
                if self.mode == Mode.POSITION:
                    self.torque_commands += 1
                    if self.torque_commands == 1:
                        self.plant.release()
                self.plant.apply(self.convention.elbow_nm(self._torque_motor_nm))
            reply = self._encode_reply(parsed.query) if parsed.query else None
            self._sample = self._frame  # what the IMU reports for this cycle
            count = self.commands
        wants_reply = bool(message.arbitration_id & 0x8000) and reply is not None
        if wants_reply and not _reached(count, self.faults.drop_replies_from):
            if _reached(count, self.faults.delay_replies_from):
                time.sleep(self.faults.reply_delay_s)
            source = (message.arbitration_id >> 8) & 0x7F
            self._bus.send(
                can.Message(
                    arbitration_id=(self.motor_id << 8) | source,
                    data=reply,
                    is_extended_id=True,
                    is_fd=True,
                    bitrate_switch=True,
                )
            )

    def _apply_writes(self, command: dict[int, float]) -> None:
        if _reached(self.commands, self.faults.fault_from):
            self.mode, self.fault = Mode.FAULT, self.faults.fault_code
        for register in (Register.SET_OUTPUT_NEAREST, Register.SET_OUTPUT_EXACT):
            if register in command:
                self._offset_rev = float(command[register]) - self._raw_position_rev()
        if Register.MODE not in command:
            return
        requested = Mode(int(command[Register.MODE]))
        if requested == Mode.STOPPED:
            self.mode, self.fault, self._torque_motor_nm = Mode.STOPPED, 0, 0.0
            self._watchdog_s = math.inf
            return
        if self.mode in (Mode.FAULT, Mode.TIMEOUT):
            self._torque_motor_nm = 0.0  # latched until a stop command, as the firmware does
            return
        if requested != Mode.POSITION:
            self.mode, self._torque_motor_nm = requested, 0.0
            return
        self.mode = Mode.POSITION
        kp = command.get(Register.COMMAND_KP_SCALE, 1.0)
        kd = command.get(Register.COMMAND_KD_SCALE, 1.0)
        if kp != 0.0 or kd != 0.0:
            raise ValueError("the virtual moteus models torque mode only (kp = kd = 0)")
        torque = command.get(Register.COMMAND_FEEDFORWARD_TORQUE, 0.0)
        limit = command.get(Register.COMMAND_POSITION_MAX_TORQUE, math.inf)
        self._torque_motor_nm = max(-limit, min(limit, float(torque)))
        timeout = command.get(Register.COMMAND_TIMEOUT, math.nan)
        self._watchdog_s = float(timeout) if math.isfinite(timeout) and timeout > 0 else math.inf

    def _raw_position_rev(self) -> float:
        assert self._frame is not None
        return self.convention.motor_rev(self._frame.elbow_pos_rad)

    def _register_values(self) -> dict[int, float]:
        assert self._frame is not None
        frame, conv = self._frame, self.convention
        torque = self._torque_motor_nm
        gpio = self.faults.estop_gpio if _reached(self.commands, self.faults.estop_from) else (0, 0)
        return {
            Register.MODE: int(self.mode),
            Register.POSITION: self._raw_position_rev() + self._offset_rev,
            Register.VELOCITY: conv.motor_rev_s(frame.elbow_vel_rad_s),
            Register.TORQUE: torque,
            Register.Q_CURRENT: torque / _QDD100_TORQUE_CONSTANT_NM_A,
            Register.D_CURRENT: 0.0,
            Register.ABS_POSITION: 0.0,
            Register.POWER: 0.0,
            Register.MOTOR_TEMPERATURE: _BOARD_TEMPERATURE_C,
            Register.TRAJECTORY_COMPLETE: 0,
            Register.REZERO_STATE: 1,
            Register.VOLTAGE: _SUPPLY_V,
            Register.TEMPERATURE: _BOARD_TEMPERATURE_C,
            Register.FAULT: self.fault,
            Register.AUX1_GPIO_STATUS: gpio[0],
            Register.AUX2_GPIO_STATUS: gpio[1],
        }

    def _encode_reply(self, query: list[tuple[int, int]]) -> bytes:
        """The reply to the queried (register, resolution) pairs, grouped as the firmware does."""
        values = self._register_values()
        known = {reg: res for reg, res in query if reg in values}
        buf = io.BytesIO()
        writer = Writer(buf)
        if known:
            low, high = min(known), max(known)
            combiner = mp.WriteCombiner(
                writer,
                mp.REPLY_BASE,
                low,
                [known.get(reg, mp.IGNORE) for reg in range(low, high + 1)],
            )
            for reg in range(low, high + 1):
                if combiner.maybe_write():
                    _ENCODERS[reg](writer, values[reg], known[reg])
        for reg, _ in query:
            if reg not in values:
                writer.write_int8(mp.READ_ERROR)
                writer.write_varuint(reg)
                writer.write_varuint(_READ_ERROR_UNKNOWN_REGISTER)
        return buf.getvalue()


class VirtualImu:
    """The plant's IMU as the backend sees it; silent once the fault plan says so."""

    request_attitude = False

    def __init__(self, device: VirtualMoteus) -> None:
        self._device = device

    def read(self, cycle_results: list) -> ImuReading | None:
        if _reached(self._device.commands, self._device.faults.imu_dropout_from):
            return None
        frame = self._device.latest()
        if frame is None:
            return None
        return ImuReading(
            gyro_rad_s=frame.imu_gyro_rad_s,
            accel_m_s2=frame.imu_accel_m_s2,
            attitude_wxyz=frame.imu_attitude_wxyz,
        )
