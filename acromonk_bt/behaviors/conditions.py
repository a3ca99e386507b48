"""Conditions on the estimated state (never simulation ground truth): fixed points, rest."""

from __future__ import annotations

import math

import numpy as np
from py_trees.common import Access, Status

from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.base import AcromonkBehaviour
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import PinnedModel, RobotModel, Support

FIXED_POINTS = ("Z", "B", "F")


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
    """SUCCESS when both joint rates are below ``rate_rad_s`` (the robot has come to rest)."""

    def __init__(self, name: str, rate_rad_s: float = 0.2) -> None:
        super().__init__(name)
        self.rate_rad_s = rate_rad_s

    def update(self) -> Status:
        x = self._x()
        rate = max(abs(x[2]), abs(x[3]))
        self.feedback_message = f"max joint rate {rate:.2f} rad/s"
        return Status.SUCCESS if rate < self.rate_rad_s else Status.FAILURE
