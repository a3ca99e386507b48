"""Open loop: the plan's torque u*(t) and nothing else; the baseline feedback must beat."""

from __future__ import annotations

import numpy as np

from acromonk_bt.control.base import DEFAULT_TORQUE_LIMIT_NM, Controller
from acromonk_bt.control.schedule import DEFAULT_SCHEDULE_PERIOD_S, Schedule, sampled_plan
from acromonk_bt.trajectory import Trajectory


class FeedforwardController(Controller):
    """Replays u*(t) whatever the state (for comparisons and torque replays)."""

    def __init__(
        self,
        torque_limit_nm: float = DEFAULT_TORQUE_LIMIT_NM,
        schedule_period_s: float = DEFAULT_SCHEDULE_PERIOD_S,
    ) -> None:
        super().__init__(torque_limit_nm)
        self.schedule_period_s = schedule_period_s
        self._schedule: Schedule | None = None

    def _prepare(self, trajectory: Trajectory | None) -> None:
        times, _, inputs = sampled_plan(trajectory, self.schedule_period_s)
        self._schedule = Schedule(times, inputs[:, None])

    def _compute(self, t_s: float, x: np.ndarray) -> float:
        return self._schedule.at(t_s)[0]
