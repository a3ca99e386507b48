"""Conditions on the estimated state (never simulation ground truth): fixed points, rest;
and ``Check``, a comparison of a number on the blackboard."""

from __future__ import annotations

import math
import operator
from collections.abc import Callable
from typing import Any

import numpy as np
import py_trees
from py_trees.common import Access, Status

from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.base import AcromonkBehaviour
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import PinnedModel, RobotModel, Support

FIXED_POINTS = ("Z", "B", "F")
_MAX_TICK_GAP_S = 0.05  # a longer gap between ticks restarts the calm count


class AtFixedPoint(AcromonkBehaviour):
    """SUCCESS when the robot is at fixed point Z, B or F, else FAILURE.

    B / F: the swing hook (by forward kinematics of the estimated state) is within
    ``tolerance_m`` of the bar behind / ahead of the support bar. Z: hanging from the
    support bar alone, the swing hook farther than ``tolerance_m`` from every other bar
    and the elbow within ``elbow_tolerance_rad`` of straight.
    """

    def __init__(
        self, name: str, point: str, tolerance_m: float = 0.04, elbow_tolerance_rad: float = 0.5
    ) -> None:
        super().__init__(name)
        self.point = point
        self.tolerance_m = tolerance_m
        self.elbow_tolerance_rad = elbow_tolerance_rad
        self.bb.register_key(key=keys.BAR, access=Access.READ)
        self._pinned: dict[Support, PinnedModel] = {}
        self._bars_y_m = np.zeros(0)

    def setup(self, **kwargs: object) -> None:
        model, ladder = kwargs["model"], kwargs["ladder"]
        assert isinstance(model, RobotModel) and isinstance(ladder, Ladder)
        self._pinned = {support: model.pinned(support) for support in Support}
        self._bars_y_m = np.asarray(ladder.bar_positions_m)

    def _hook_distance_m(self, support: Support, x: np.ndarray, bar: int, other: int) -> float:
        """Distance from the swing hook to bar ``other``, the support hook on bar ``bar``."""
        if not 0 <= other < self._bars_y_m.size:
            return math.inf
        pinned = self._pinned[support]
        hook_yz = pinned.frame_position(pinned.swing_hook, x[:2])
        target_yz = np.array([self._bars_y_m[other] - self._bars_y_m[bar], 0.0])
        return float(np.linalg.norm(hook_yz - target_yz))

    def update(self) -> Status:
        x, support, bar = self._x(), self._support(), self.bb.get(keys.BAR)
        if not np.all(np.isfinite(x)):
            self.feedback_message = "no valid state estimate"
            return Status.FAILURE
        if self.point == "Z":
            near = min(self._hook_distance_m(support, x, bar, bar + d) for d in (-1, 1))
            ok = near > self.tolerance_m and abs(x[1]) <= self.elbow_tolerance_rad
            self.feedback_message = f"hook {near:.3f} m from the nearest bar, q2 = {x[1]:.2f}"
        else:
            other = bar + (1 if self.point == "F" else -1)
            dist = self._hook_distance_m(support, x, bar, other)
            ok = dist <= self.tolerance_m
            self.feedback_message = f"hook {dist:.3f} m from bar {other}"
        return Status.SUCCESS if ok else Status.FAILURE


class Settled(AcromonkBehaviour):
    """SUCCESS when both joint rates have stayed below ``rate_rad_s`` for ``hold_s``.

    The hold tells rest from the turning point of a swing, where both rates also pass
    through small values. Calm ticks count while the node is ticked every control period
    (inside a ``failure_is_running`` wait it is re-initialised each tick).
    """

    def __init__(self, name: str, rate_rad_s: float = 0.2, hold_s: float = 0.0) -> None:
        super().__init__(name)
        self.rate_rad_s = rate_rad_s
        self.hold_s = hold_s
        self._calm_since_s: float | None = None
        self._last_tick_s = -math.inf

    def update(self) -> Status:
        x, now_s = self._x(), self._time_s()
        rate = max(abs(x[2]), abs(x[3]))
        calm = bool(rate < self.rate_rad_s)
        if not calm:
            self._calm_since_s = None
        elif self._calm_since_s is None or now_s - self._last_tick_s > _MAX_TICK_GAP_S:
            self._calm_since_s = now_s
        self._last_tick_s = now_s
        calm_s = 0.0 if self._calm_since_s is None else now_s - self._calm_since_s
        self.feedback_message = f"max joint rate {rate:.2f} rad/s, calm for {calm_s:.2f} s"
        return Status.SUCCESS if calm and calm_s >= self.hold_s else Status.FAILURE


OPERATORS: dict[str, Callable[[Any, Any], bool]] = {
    "==": operator.eq,
    "!=": operator.ne,
    "<": operator.lt,
    "<=": operator.le,
    ">": operator.gt,
    ">=": operator.ge,
}


class Check(py_trees.behaviour.Behaviour):
    """SUCCESS when blackboard ``key`` compares true with ``value``, else FAILURE."""

    def __init__(self, name: str, key: str, op: str, value: float) -> None:
        super().__init__(name=name)
        self.key, self.op, self.value = key, op, value
        self.bb = self.attach_blackboard_client(name=name)
        self.bb.register_key(key=key, access=Access.READ)

    def update(self) -> Status:
        current = self.bb.get(self.key)
        self.feedback_message = f"{self.key} = {current}"
        return Status.SUCCESS if OPERATORS[self.op](current, self.value) else Status.FAILURE
