"""What every backend (MuJoCo simulation, the robot over CAN) offers the runner.

Nothing downstream of ``Backend.read()`` knows which backend it talks to. Readings are
in the motor's own convention (the encoder measures arm 2 relative to arm 1) and the
IMU's own frame; the estimator turns them into the pinned state ``x``.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import NamedTuple, Protocol

from acromonk_bt.model import Support


class FixedPoint(str, Enum):
    """The paper's fixed points: hanging (Z), swing hook on the bar behind (B) or ahead (F)."""

    Z = "Z"
    B = "B"
    F = "F"


@dataclass(frozen=True)
class InitialCondition:
    """Where a run starts.

    Either a fixed point (``fixed_point``) with the support hook on bar ``support_bar``
    (in B the swing hook is on ``support_bar - 1``, in F on ``support_bar + 1``), or an
    explicit pinned state ``x`` (hanging from ``support`` on ``support_bar``).
    """

    fixed_point: FixedPoint | None = FixedPoint.B
    support_bar: int = 1
    support: Support = Support.HOOK_1
    x: tuple[float, float, float, float] | None = None

    def __post_init__(self) -> None:
        if (self.fixed_point is None) == (self.x is None):
            raise ValueError("give exactly one of fixed_point and x")


class SensorFrame(NamedTuple):
    """One reading of every sensor the hardware has, and no more.

    Immutable and cheap to make (a tuple: ~0.5 us against a frozen dataclass's ~2-4 us,
    paid every control tick); change a field with ``frame._replace(name=value)``. The IMU's
    vectors are tuples of floats too: immutable like the frame, and each a few additions
    where a small numpy array costs ~0.7 us to make (the simulation makes three a tick).

    Attributes:
        time_s: backend clock at the reading (simulation time, or monotonic wall time).
        elbow_pos_rad, elbow_vel_rad_s: qdd100 encoder, arm 2 relative to arm 1.
        elbow_torque_nm: the motor's measured torque, motor convention.
        imu_gyro_rad_s: IMU angular rate in the IMU frame (x, y, z).
        imu_accel_m_s2: IMU specific force in the IMU frame (x, y, z).
        imu_attitude_wxyz: attitude estimate (IMU frame in a gravity-aligned frame of
            arbitrary yaw, as the pi3hat reports it), unit quaternion (w, x, y, z).
        motor_fault: the motor's fault code, 0 when healthy.
        valid: False when a reading is missing (dropped reply, IMU dropout).
    """

    time_s: float
    elbow_pos_rad: float
    elbow_vel_rad_s: float
    elbow_torque_nm: float
    imu_gyro_rad_s: tuple[float, float, float] = (0.0, 0.0, 0.0)
    imu_accel_m_s2: tuple[float, float, float] = (0.0, 0.0, 0.0)
    imu_attitude_wxyz: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    motor_fault: int = 0
    valid: bool = True


class BackendStop(RuntimeError):  # noqa: N818 (a stop, not an error of the code)
    """The backend stopped the motor by itself (a safety check, a signal): the run ends.

    ``reason`` is one line for the user; ``exit_code`` is what the CLI returns (non-zero).
    """

    def __init__(self, reason: str, exit_code: int = 1) -> None:
        super().__init__(reason)
        self.reason = reason
        self.exit_code = exit_code


class Backend(Protocol):
    """A robot the runner can drive at its control rate.

    A backend whose torque takes effect later than the reading it was computed from says so
    in ``actuation_delay_s`` (s; absent: 0): the runner hands it to the controllers. A
    simulated one names its hooks in ``hook_geometry`` (absent: the hand-made chain), which
    the swing nodes' bar-clearance shell then describes.
    """

    control_period_s: float

    def reset(self, initial: InitialCondition, seed: int | None = None) -> SensorFrame:
        """Put the robot at ``initial`` and return the first reading."""

    def read(self) -> SensorFrame:
        """The latest sensor reading."""

    def apply(self, torque_nm: float) -> None:
        """Command the elbow torque (motor convention) until the next ``apply``."""

    def step(self) -> None:
        """Advance to the next control tick (the simulation integrates; hardware waits).

        Any call may raise ``BackendStop`` once the backend has stopped the motor itself.
        """

    def close(self) -> None:
        """Stop the motor and release the backend; safe to call twice."""
