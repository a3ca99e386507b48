"""The hardware configuration: a YAML file validated into frozen dataclasses.

Every bad key or value is refused with a one-line ``UsageError`` naming the file, the key
and the fix, before anything talks to the bus.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any

import yaml

from acromonk_bt.errors import UsageError, number_written_as_text
from acromonk_bt.hw.safety import rest_window_needed_s
from acromonk_bt.ladder import Ladder

TRANSPORTS = ("python-can", "pi3hat")
IMU_SOURCES = ("pi3hat", "virtual", "none")
PLANTS = ("pinned", "mujoco")
ESTOP_SOURCES = ("none", "moteus_aux")


@dataclass(frozen=True)
class BusConfig:
    """Where the moteus is: a python-can interface and channel, or a pi3hat CAN port."""

    transport: str = "python-can"
    interface: str = "socketcan"  # python-can interface: socketcan, pcan, virtual, ...
    channel: str = "can0"
    pi3hat_bus: int = 1  # JC1..JC5 on the pi3hat


@dataclass(frozen=True)
class MotorConfig:
    """The qdd100's id, mounting sign and the limits the backend enforces on it."""

    id: int = 1
    direction: int = 1
    torque_limit_nm: float = 3.5  # every command is clamped to this
    abort_torque_nm: float = 8.0  # a request beyond this is a bug upstream: stop
    velocity_limit_rad_s: float = 20.0  # a measured elbow rate beyond this: stop
    watchdog_timeout_s: float = 0.02  # the moteus stops by itself without commands
    # white noise (std) of the moteus velocity estimate: the EKF's figure (estimation/ekf.py)
    velocity_noise_rad_s: float = 0.05


@dataclass(frozen=True)
class ImuConfig:
    """Where the IMU readings come from and how the board sits in the URDF ``imu`` frame."""

    source: str = "pi3hat"
    mounting_rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rest_rate_limit_rad_s: float = 0.05  # pre-start check: the robot hangs still
    gyro_noise_rad_s: float = 0.03  # white noise (std) per axis: the EKF's figure
    max_missing_readings: int = 1  # consecutive dropouts tolerated before a stop


@dataclass(frozen=True)
class ControlConfig:
    """Control rate and the deadline monitor's margin."""

    rate_hz: float = 300.0
    # A tick that starts, or a reply that comes, later than this: stop. On the robot well
    # under a period; a loaded desktop running the virtual bus needs more (bench_can.py).
    deadline_margin_s: float = 0.002
    # SCHED_FIFO priority (1-99) for the control process (and the virtual plant) during a
    # run, 0 for normal scheduling; not permitted: a warning and normal scheduling
    realtime_priority: int = 0

    @property
    def period_s(self) -> float:
        return 1.0 / self.rate_hz


@dataclass(frozen=True)
class StartConfig:
    """The pre-start check: how long the robot is watched at rest, how far the measured pose
    may be from the first node's, and the ladder spacing that places B and F when no
    mission gives a ladder."""

    rest_window_s: float = 0.2  # the rates are judged over this many seconds of samples
    rest_timeout_s: float = 1.0  # windows follow one another until one is at rest, this long
    pose_tolerance_rad: float = 0.35
    ladder_spacing_m: float = 0.34


@dataclass(frozen=True)
class EStopConfig:
    """The e-stop button, read through a moteus aux GPIO pin in every reply.

    Wire a normally-closed button from the pin to ground with the pin's pull-up on: pressed
    (or a cut wire) reads ``pressed_level`` = 1, so a broken button also stops the motor.
    """

    source: str = "none"
    aux_port: int = 2
    pin: int = 0
    pressed_level: int = 1


@dataclass(frozen=True)
class VirtualConfig:
    """The simulated moteus on a python-can virtual bus (tests, ``configs/virtual.yaml``)."""

    plant: str = "pinned"


@dataclass(frozen=True)
class HwConfig:
    """Everything the hardware backend needs; ``virtual`` only for the virtual bus."""

    bus: BusConfig = field(default_factory=BusConfig)
    motor: MotorConfig = field(default_factory=MotorConfig)
    imu: ImuConfig = field(default_factory=ImuConfig)
    control: ControlConfig = field(default_factory=ControlConfig)
    start: StartConfig = field(default_factory=StartConfig)
    estop: EStopConfig = field(default_factory=EStopConfig)
    virtual: VirtualConfig | None = None
    where: str = "hw config"

    @property
    def is_virtual(self) -> bool:
        return self.bus.transport == "python-can" and self.bus.interface == "virtual"


def _number(where: str, key: str, value: Any, *, low: float, high: float, integer: bool) -> Any:
    kind = "an integer" if integer else "a number"
    ok = isinstance(value, int) if integer else isinstance(value, (int, float))
    if isinstance(value, bool) or not ok or not math.isfinite(float(value)):
        hint = number_written_as_text(value) or f"use {kind} in [{low}, {high}]"
        raise UsageError(where, f"{key} = {value!r} is not {kind}", hint)
    if not low <= value <= high:
        raise UsageError(where, f"{key} = {value} is out of range", f"use [{low}, {high}]")
    return int(value) if integer else float(value)


def _choice(where: str, key: str, value: Any, choices: tuple[str, ...]) -> str:
    if value not in choices:
        raise UsageError(
            where, f"{key} = {value!r} is not known", f"use one of {', '.join(choices)}"
        )
    return str(value)


_LIMITS: dict[str, tuple[float, float, bool]] = {
    "bus.pi3hat_bus": (1, 5, True),
    "motor.id": (1, 126, True),
    "motor.torque_limit_nm": (0.0, 16.0, False),
    "motor.abort_torque_nm": (0.0, 100.0, False),
    "motor.velocity_limit_rad_s": (0.1, 40.0, False),
    "motor.watchdog_timeout_s": (0.001, 2.0, False),
    "motor.velocity_noise_rad_s": (0.0, 1.0, False),
    "imu.rest_rate_limit_rad_s": (0.001, 1.0, False),
    "imu.gyro_noise_rad_s": (0.0, 1.0, False),
    "imu.max_missing_readings": (0, 10, True),
    "control.rate_hz": (10.0, 2000.0, False),
    "control.deadline_margin_s": (0.0001, 1.0, False),
    "control.realtime_priority": (0, 99, True),
    "start.rest_window_s": (0.01, 5.0, False),
    "start.rest_timeout_s": (0.01, 60.0, False),
    "start.pose_tolerance_rad": (0.0, math.pi, False),
    "start.ladder_spacing_m": (0.1, 1.0, False),
    "estop.aux_port": (1, 2, True),
    "estop.pin": (0, 4, True),
    "estop.pressed_level": (0, 1, True),
}
_CHOICES = {
    "bus.transport": TRANSPORTS,
    "imu.source": IMU_SOURCES,
    "virtual.plant": PLANTS,
    "estop.source": ESTOP_SOURCES,
}


def _section(where: str, name: str, cls: type, raw: Any) -> Any:
    """One section (a mapping) of the file as its dataclass; unknown keys are errors."""
    if raw is None:
        raw = {}
    if not isinstance(raw, dict):
        raise UsageError(where, f"{name} is {type(raw).__name__}, not a mapping", "see configs/")
    known = {f.name for f in fields(cls)}
    values: dict[str, Any] = {}
    for key, value in raw.items():
        full = f"{name}.{key}"
        if key not in known:
            raise UsageError(where, f"unknown key {full}", f"known: {', '.join(sorted(known))}")
        if full in _LIMITS:
            low, high, integer = _LIMITS[full]
            value = _number(where, full, value, low=low, high=high, integer=integer)
        elif full in _CHOICES:
            value = _choice(where, full, value, _CHOICES[full])
        elif full == "motor.direction":
            if value not in (1, -1) or isinstance(value, bool):
                raise UsageError(where, f"{full} = {value!r}", "use 1 or -1")
        elif full == "imu.mounting_rpy_deg":
            if not isinstance(value, list) or len(value) != 3:
                raise UsageError(where, f"{full} = {value!r}", "use [roll, pitch, yaw] in degrees")
            value = tuple(
                _number(where, full, v, low=-360.0, high=360.0, integer=False) for v in value
            )
        elif not isinstance(value, str) or not value:
            raise UsageError(where, f"{full} = {value!r} is not a name", "use a string")
        values[key] = value
    return cls(**values)


def parse_hw_config(raw: Any, where: str = "hw config") -> HwConfig:
    """Validate a parsed YAML document into ``HwConfig``."""
    if not isinstance(raw, dict):
        raise UsageError(where, "the file is not a YAML mapping", "see configs/virtual.yaml")
    sections = {
        "bus": BusConfig,
        "motor": MotorConfig,
        "imu": ImuConfig,
        "control": ControlConfig,
        "start": StartConfig,
        "estop": EStopConfig,
        "virtual": VirtualConfig,
    }
    for key in raw:
        if key not in sections:
            raise UsageError(where, f"unknown section {key}", f"known: {', '.join(sections)}")
    parts = {name: _section(where, name, cls, raw.get(name)) for name, cls in sections.items()}
    if "virtual" not in raw:
        parts["virtual"] = None
    config = HwConfig(**parts, where=where)
    _check_consistency(config)
    return config


def _check_consistency(config: HwConfig) -> None:
    where, bus, motor, imu = config.where, config.bus, config.motor, config.imu
    if motor.abort_torque_nm < motor.torque_limit_nm:
        raise UsageError(
            where,
            f"motor.abort_torque_nm = {motor.abort_torque_nm} is below "
            f"motor.torque_limit_nm = {motor.torque_limit_nm}",
            "the abort threshold must be at least the clamp",
        )
    period_s, margin_s = config.control.period_s, config.control.deadline_margin_s
    if motor.watchdog_timeout_s < max(2.0 * period_s, period_s + margin_s):
        raise UsageError(
            where,
            f"motor.watchdog_timeout_s = {motor.watchdog_timeout_s} is under "
            f"{max(2.0 * period_s, period_s + margin_s):.4f} s (two control periods, and one "
            "period plus the deadline margin)",
            "the motor would time out between regular commands",
        )
    noise_rad_s = max(motor.velocity_noise_rad_s, imu.gyro_noise_rad_s)
    needed_s = rest_window_needed_s(imu.rest_rate_limit_rad_s, noise_rad_s, period_s)
    if config.start.rest_window_s < needed_s:
        raise UsageError(
            where,
            f"start.rest_window_s = {config.start.rest_window_s} is too short for "
            f"{noise_rad_s} rad/s of rate noise against imu.rest_rate_limit_rad_s = "
            f"{imu.rest_rate_limit_rad_s}: a robot at rest would be refused",
            f"use at least {math.ceil(needed_s * 100) / 100:.2f} s",
        )
    if config.start.rest_timeout_s < config.start.rest_window_s:
        raise UsageError(
            where,
            f"start.rest_timeout_s = {config.start.rest_timeout_s} is shorter than "
            f"start.rest_window_s = {config.start.rest_window_s}",
            "the pre-start check waits at least one window",
        )
    if imu.source == "pi3hat" and bus.transport != "pi3hat":
        raise UsageError(where, "imu.source = pi3hat needs bus.transport = pi3hat")
    if imu.source == "virtual" and not config.is_virtual:
        raise UsageError(where, "imu.source = virtual needs bus.interface = virtual")
    if config.is_virtual and config.virtual is None:
        raise UsageError(where, "bus.interface = virtual needs a virtual section", "plant: pinned")
    if config.virtual is not None and not config.is_virtual:
        raise UsageError(where, "a virtual section needs bus.interface = virtual")


def default_ladder(config: HwConfig) -> Ladder:
    """The paper's six bars at ``start.ladder_spacing_m``, when no mission gives a ladder."""
    return Ladder.uniform(spacing_m=config.start.ladder_spacing_m)


def load_hw_config(path: str | Path) -> HwConfig:
    """Read and validate a hardware config file."""
    path = Path(path)
    where = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise UsageError(where, "no such hardware config", "see configs/ for examples") from None
    except OSError as exc:
        raise UsageError(where, f"cannot read it ({exc.strerror})") from None
    try:
        raw = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f":{mark.line + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or "not valid YAML"
        raise UsageError(f"{where}{line}", f"YAML error: {problem}", "fix the syntax") from None
    return parse_hw_config(raw, where)
