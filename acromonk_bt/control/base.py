"""The controller contract that every swing controller (PD, TVLQR, RL policy) follows.

A swing node owns one controller: it calls ``reset(trajectory)`` when the swing starts and
``torque(t_s, x)`` every tick. The base class does the checks, the saturation and the
fault bookkeeping once, so a controller only writes ``_compute``. Per-plan work (sampling,
TVLQR gains: ``_prepare``) runs when ``reset`` is given a plan other than the one it last
prepared (plans are immutable, so identity is enough): call ``reset`` once in the node's
``setup()`` and the one in ``initialise()`` only restarts the swing (microseconds, so the
first tick of a swing is as fast as any other).
"""

from __future__ import annotations

import logging
import math
from abc import ABC, abstractmethod
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from acromonk_bt.trajectory import InvalidTrajectoryError, Trajectory

if TYPE_CHECKING:
    from acromonk_bt.control.delay import ActuationDelay
    from acromonk_bt.model import PinnedModel

log = logging.getLogger(__name__)

DEFAULT_TORQUE_LIMIT_NM = 3.0  # the paper's u_lim (Sec. III-C)


class Controller(ABC):
    """Torque for the pinned model's elbow, saturated at ``torque_limit_nm``.

    ``x`` is the pinned state [q1, q2, dq1, dq2] of the current support; the returned
    torque is the pinned model's u (the runner applies the motor's sign convention).
    A non-finite state or result gives zero torque and records ``last_fault``.
    """

    requires_trajectory: ClassVar[bool] = True  # False for policies that need no plan
    # how long the controller flies a swing, None: the plan's duration (the RL policy: its
    # training episodes' length)
    horizon_s: float | None = None

    def __init__(self, torque_limit_nm: float = DEFAULT_TORQUE_LIMIT_NM) -> None:
        if not math.isfinite(torque_limit_nm) or torque_limit_nm <= 0.0:
            raise ValueError(f"torque_limit_nm = {torque_limit_nm}: must be positive")
        self.torque_limit_nm = float(torque_limit_nm)
        self.trajectory: Trajectory | None = None
        self.last_fault: str | None = None
        self.fault_count = 0
        self._ready = False
        self._prepared_for: Trajectory | None = None
        self._prepared = False
        self.delay: ActuationDelay | None = None

    def compensate_delay(self, model: PinnedModel, delay_s: float, period_s: float) -> None:
        """Act on the state predicted with ``model`` for when the torque takes effect,
        ``delay_s`` after the reading (``control.delay``), against the plan at that time."""
        from acromonk_bt.control.delay import ActuationDelay  # it steps the model (rollout)

        self.delay = ActuationDelay(model, delay_s, period_s)

    def reset(self, trajectory: Trajectory | None) -> None:
        """Start a swing along ``trajectory`` (None for controllers that need no plan).

        Raises ``InvalidTrajectoryError`` (one line) for anything but a valid Trajectory;
        ``Trajectory`` itself refuses NaN, non-increasing time and a state dimension != 4.
        """
        name = type(self).__name__
        if trajectory is None and self.requires_trajectory:
            raise InvalidTrajectoryError(f"{name}.reset: needs a trajectory to track, got None")
        if trajectory is not None and not isinstance(trajectory, Trajectory):
            raise InvalidTrajectoryError(
                f"{name}.reset: expected a Trajectory, got {type(trajectory).__name__}"
            )
        self._ready = False
        if not self._prepared or trajectory is not self._prepared_for:
            self._prepared = False
            self._prepare(trajectory)
            self._prepared_for, self._prepared = trajectory, True
        self.trajectory = trajectory
        self.last_fault = None
        if self.delay is not None:
            self.delay.reset()
        self._on_reset(trajectory)
        self._ready = True

    def torque(self, t_s: float, x: np.ndarray) -> float:
        """Saturated elbow torque at swing time ``t_s`` (s since reset) for state ``x`` (4,)."""
        if not self._ready:
            raise RuntimeError(f"{type(self).__name__}.torque called before reset()")
        x = np.asarray(x, dtype=float)
        if x.shape != (4,):
            raise ValueError(f"state must be [q1, q2, dq1, dq2], got shape {x.shape}")
        if not (math.isfinite(t_s) and all(map(math.isfinite, x.tolist()))):
            return self._sent(self._fault(f"non-finite input t={t_s}, x={x.tolist()}"))
        if self.delay is not None:
            x, t_s = self.delay.predicted(x), t_s + self.delay.delay_s
        tau = float(self._compute(t_s, x))
        if not math.isfinite(tau):
            return self._sent(self._fault(f"{type(self).__name__} computed {tau} at t={t_s:.4f} s"))
        return self._sent(min(max(tau, -self.torque_limit_nm), self.torque_limit_nm))

    def _sent(self, torque_nm: float) -> float:
        if self.delay is not None:
            self.delay.sent(torque_nm)
        return torque_nm

    @property
    def finished(self) -> bool:
        """The controller ended the swing itself (the RL policy at q_F, where its training
        episodes ended): the swing node hands over to the catch. Plan trackers never do."""
        return False

    def desired(self, t_s: float) -> np.ndarray | None:
        """The nominal state at ``t_s``, for logging; None without a plan."""
        return None if self.trajectory is None else self.trajectory.state(t_s)

    def _fault(self, message: str) -> float:
        self.last_fault = message
        self.fault_count += 1
        log.error("controller fault, torque set to 0: %s", message)
        return 0.0

    def _prepare(self, trajectory: Trajectory | None) -> None:  # noqa: B027 - optional hook
        """Per-plan set-up (schedules, gains), once per plan; the default needs none."""

    def _on_reset(self, trajectory: Trajectory | None) -> None:  # noqa: B027 - optional hook
        """Per-swing state (a policy's held action, a lookup's time shift); cheap."""

    @abstractmethod
    def _compute(self, t_s: float, x: np.ndarray) -> float:
        """The unsaturated torque; x is finite here."""
