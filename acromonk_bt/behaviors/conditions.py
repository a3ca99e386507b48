"""Conditions on the estimated state (never simulation ground truth): fixed points, which
hook holds, rest; and ``Check``, a comparison of a number on the blackboard."""

from __future__ import annotations

import math
import operator
from collections import deque
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np
import py_trees
from py_trees.common import Access, Status

from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.base import AcromonkBehaviour
from acromonk_bt.behaviors.limits import MAX_CHECK_VALUE
from acromonk_bt.behaviors.params import ANGLE, PAUSE, RATE, Param
from acromonk_bt.behaviors.validation import NodeCheck, check_comparison
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import PinnedModel, RobotModel, Support

FIXED_POINTS = ("Z", "B", "F")
NEIGHBOUR_BARS = {"ahead": 1, "behind": -1}
# A hook within this of a bar's centre is on that bar (at_fixed_point's B / F,
# swing_hook_holds' both hooks on bars, the catch's missed hook when farther).
ON_BAR_M = 0.04
# At rest the holding hook has the centre of mass straight below it (measured in the scene,
# from the EKF: 0.01 rad off); wait_settled's 0.3 rad/s leaves a swing of ~0.06 rad.
HANG_TOLERANCE_RAD = 0.35
_MAX_TICK_GAP_S = 0.05  # a longer gap between ticks restarts the calm count
# Both hooks in their grooves, from the estimate (the catch's seat test; docs/trees.md, "The
# catch's seat phase"): seated 0-1 mm in the scene and on the virtual robot; a hook resting
# on its bar beside its groove 4.6-5.4 mm, on top of it 17-19 mm.
SEAT_TOLERANCE_M = 0.003
SEAT_WINDOW_S = 0.1  # the seat test's mean: long enough that sensor noise does not decide it


def hang_angle_rad(pivot_yz: np.ndarray, com_yz: np.ndarray) -> float:
    """Angle of the centre of mass about a pivot from the downward vertical, rad (0: hanging
    straight below it, pi: standing straight above it)."""
    d = np.asarray(com_yz) - np.asarray(pivot_yz)
    return math.atan2(float(d[0]), -float(d[1]))


class SeatWindow:
    """The swing hook's mean offset from its bar over the last ``window_s``: the seat test
    of ``at_fixed_point``'s hold and of the catch's seat phase. The mean of the offset
    *vector*: the mean of its length would grow with the sensor noise."""

    def __init__(self, window_s: float) -> None:
        self.window_s = window_s
        self.since_s = math.nan
        self.mean_yz = np.full(2, math.nan)  # the mean offset over the window, m
        self._samples: deque[tuple[float, np.ndarray]] = deque()

    def clear(self) -> None:
        self.since_s = math.nan
        self._samples.clear()

    def add(self, now_s: float, offset_yz: np.ndarray) -> float:
        """Add this tick's offset; the length of the mean offset over the window, m."""
        if math.isnan(self.since_s):
            self.since_s = now_s
        samples = self._samples
        samples.append((now_s, offset_yz))
        while now_s - samples[0][0] > self.window_s:
            samples.popleft()
        self.mean_yz = np.mean([o for _, o in samples], axis=0)
        return float(np.linalg.norm(self.mean_yz))

    def full(self, now_s: float) -> bool:
        """The window has been filled since the last ``clear`` (to a microsecond: ticks a
        window apart differ by its length up to rounding)."""
        return now_s - self.since_s >= self.window_s - 1e-6


class LadderNode(AcromonkBehaviour):
    """A node that judges the estimated configuration against the ladder's bars.

    The estimate's pinned coordinates put the support hook on its bar's centre; with it the
    forward kinematics give where the swing hook and the centre of mass are (``_pose``).
    """

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.bb.register_key(key=keys.BAR, access=Access.READ)
        self._pinned: dict[Support, PinnedModel] = {}
        self._bars_y_m = np.zeros(0)

    def setup(self, **kwargs: object) -> None:
        model, ladder = kwargs["model"], kwargs["ladder"]
        assert isinstance(model, RobotModel) and isinstance(ladder, Ladder)
        self._pinned = {support: model.pinned(support) for support in Support}
        self._bars_y_m = np.asarray(ladder.bar_positions_m)

    def _bar_offset_yz(self, bar: int, other: int) -> np.ndarray | None:
        """Bar ``other``'s centre relative to bar ``bar``'s; None when there is no such bar."""
        if not 0 <= other < self._bars_y_m.size:
            return None
        return np.array([self._bars_y_m[other] - self._bars_y_m[bar], 0.0])

    def _pose(self, support: Support, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(swing hook, centre of mass), planar, relative to the support hook, m."""
        pinned = self._pinned[support]
        return pinned.frame_position(pinned.swing_hook, x[:2]), pinned.com_position(x[:2])

    def _hook_offset_yz(
        self, support: Support, x: np.ndarray, bar: int, other: int
    ) -> np.ndarray | None:
        """The swing hook relative to bar ``other``'s centre, the support hook on bar
        ``bar``, m; None when there is no such bar."""
        target_yz = self._bar_offset_yz(bar, other)
        if target_yz is None:
            return None
        return self._pose(support, x)[0] - target_yz

    def _hook_distance_m(self, support: Support, x: np.ndarray, bar: int, other: int) -> float:
        """Distance from the swing hook to bar ``other``, the support hook on bar ``bar``."""
        offset_yz = self._hook_offset_yz(support, x, bar, other)
        return math.inf if offset_yz is None else float(np.linalg.norm(offset_yz))

    def _where(self, support: Support, x: np.ndarray, bar: int) -> str:
        """Where the estimate puts the robot, in words."""
        swing = support.other.value
        near = [
            f"{self._hook_distance_m(support, x, bar, other):.3f} m from bar {other}"
            for other in (bar - 1, bar + 1)
            if self._bar_offset_yz(bar, other) is not None
        ]
        return (
            f"{support.value} on bar {bar}, {swing} {' and '.join(near) or 'alone'}, "
            f"q2 = {x[1]:.2f} rad"
        )


class AtFixedPoint(LadderNode):
    """SUCCESS when the robot is at fixed point Z, B or F, else FAILURE.

    B / F: the swing hook (by forward kinematics of the estimated state) is within
    ``tolerance_m`` of the bar behind / ahead of the support bar. Z: hanging from the
    support bar alone, at rest (its centre of mass within ``HANG_TOLERANCE_RAD`` of the
    vertical below the support hook), the swing hook farther than ``tolerance_m`` from
    every other bar and the elbow within ``elbow_tolerance_rad`` of straight. So a robot
    that hangs from the other hook (the estimate has it above its believed support, see
    ``SwingHookHolds``) or lies off the ladder is not Z: no recovery swings from there.

    ``hold_s`` (B, F): judge the swing hook's mean offset over the last ``hold_s``, not one tick:
    SUCCESS as soon as it is within the tolerance, RUNNING until then, FAILURE once
    ``within_s`` has passed without. With a tolerance of a few millimetres this is the
    check that both hooks sit in their grooves: the estimate pins the support hook's groove
    on its bar's centre, so a hook resting on its bar outside its groove (the other one
    seated) shows as the other hook's distance from its bar; the window keeps sensor noise
    from deciding it, and ``within_s`` gives a hook pressed out of its groove by the last
    push the time to drop in (docs/trees.md, "The mission's end").

    The feedback says where the robot is, so a subtree whose start check fails says why.
    """

    DOC: ClassVar[str] = (
        "Condition on the estimated state: at Z (hanging), B or F (hook on that bar)."
    )
    PARAMETERS: ClassVar[tuple[Param, ...]] = (
        Param("point", "string", "Z, B or F", choices=FIXED_POINTS),
        Param(
            "tolerance_m", "number", "hook-to-bar distance, m", ON_BAR_M, minimum=0.0, maximum=1.0
        ),
        Param("elbow_tolerance_rad", "number", "Z: |q2| at most, rad", 0.5, **ANGLE),
        Param("hold_s", "number", "B, F: mean offset over the last hold_s, s", 0.0, **PAUSE),
        Param("within_s", "number", "B, F with hold_s: FAILURE after, s", 0.0, **PAUSE),
    )

    @classmethod
    def default_name(cls, params: dict[str, Any]) -> str:
        return f"at {params['point']}?"

    def __init__(
        self,
        name: str,
        point: str,
        tolerance_m: float = ON_BAR_M,
        elbow_tolerance_rad: float = 0.5,
        hold_s: float = 0.0,
        within_s: float = 0.0,
    ) -> None:
        super().__init__(name)
        self.point = point
        self.tolerance_m = tolerance_m
        self.elbow_tolerance_rad = elbow_tolerance_rad
        self.hold_s = hold_s
        self.within_s = max(within_s, hold_s)
        self._window = SeatWindow(hold_s)

    def initialise(self) -> None:
        self._window.clear()

    def _held_distance_m(self, offset_yz: np.ndarray) -> tuple[float, bool]:
        """The length of the hook's mean offset over the last ``hold_s``, and whether to keep
        watching: the window is not full, or the distance is out of tolerance before
        ``within_s``."""
        now_s, window = self._time_s(), self._window
        dist = window.add(now_s, offset_yz)
        return dist, not window.full(now_s) or (
            dist > self.tolerance_m and now_s - window.since_s < self.within_s
        )

    def update(self) -> Status:
        x, support, bar = self._x(), self._support(), self.bb.get(keys.BAR)
        if not np.all(np.isfinite(x)):
            self.feedback_message = "no valid state estimate"
            return Status.FAILURE
        tol = self.tolerance_m
        if self.point == "Z":
            near = min(self._hook_distance_m(support, x, bar, bar + d) for d in (-1, 1))
            hang_rad = hang_angle_rad(np.zeros(2), self._pose(support, x)[1])
            hanging = abs(hang_rad) <= HANG_TOLERANCE_RAD
            straight = abs(x[1]) <= self.elbow_tolerance_rad
            ok = near > tol and straight and hanging
            needs = (
                f"B, F need the swing hook <= {tol:g} m from bar {bar - 1} / {bar + 1}; Z needs "
                f"it farther, |q2| <= {self.elbow_tolerance_rad:g} rad and the robot hanging "
                f"below {support.value}"
            )
            if not hanging:
                needs = (
                    f"centre of mass {hang_rad:+.2f} rad from the vertical below "
                    f"{support.value}: another hook holds, or the robot is off the ladder; "
                    f"{needs}"
                )
            self.feedback_message = f"{self._where(support, x, bar)} ({needs})"
        else:
            other = bar + (1 if self.point == "F" else -1)
            offset_yz = self._hook_offset_yz(support, x, bar, other)
            if offset_yz is None:
                dist = math.inf
            elif self.hold_s > 0.0:
                dist, watching = self._held_distance_m(offset_yz)
                if watching:
                    self.feedback_message = f"hook {dist:.3f} m from bar {other}, watching"
                    return Status.RUNNING
            else:
                dist = float(np.linalg.norm(offset_yz))
            ok = dist <= tol
            self.feedback_message = f"hook {dist:.3f} m from bar {other}"
            if self.hold_s > 0.0:
                self.feedback_message += f" (mean over the last {self.hold_s:g} s)"
            if not ok:
                self.feedback_message += (
                    f" ({self.point} needs <= {tol:g} m; {self._where(support, x, bar)})"
                )
        return Status.SUCCESS if ok else Status.FAILURE


class SwingHookHolds(LadderNode):
    """SUCCESS when the robot hangs from its swing hook on the bar ahead (``bar: ahead``) or
    behind, and the support hook the tree believes in has let go of its bar.

    What the estimate knows: the IMU on link_2 gives link_2's absolute angle, the encoder
    the elbow, so the estimated q (pinned at the believed support) holds both arms' absolute
    angles whichever hook really holds; only the translation, the pivot, is assumed. (The
    EKF's prediction is pinned at the wrong hook then, but the IMU and encoder rows correct
    q at every frame.) So the node tests two hypotheses on the same configuration:

    - the support hook holds its bar: the centre of mass hangs about the support hook;
    - the swing hook holds bar ahead/behind: it hangs about the swing hook. If the support
      hook is then on its bar too (the swing hook within ``tolerance_m`` of that bar: F or
      B), both hooks hold and the support the tree believes holds: FAILURE.

    At rest the holding hook has the centre of mass straight below it; the other one has it
    far off the vertical (hanging straight from the other hook: above it). SUCCESS when the
    swing-hook hypothesis hangs within ``hang_tolerance_rad`` of the vertical and the support
    hypothesis does not. Which of the two neighbouring bars the swing hook holds cannot be
    told from these sensors (neither sees where the robot is along the ladder): ``bar``
    names the one the last swing went for. Meant for rest (the recoveries call it after
    ``wait_settled``); while swinging, the angle also moves by the swing's amplitude.
    """

    DOC: ClassVar[str] = (
        "Condition on the estimated state: the robot hangs from its swing hook on the bar "
        "ahead / behind and the support hook has let go (docs/trees.md, 'Which hook holds')."
    )
    PARAMETERS: ClassVar[tuple[Param, ...]] = (
        Param("bar", "string", "ahead or behind", choices=tuple(NEIGHBOUR_BARS)),
        Param(
            "tolerance_m",
            "number",
            "both hooks on bars within, m",
            ON_BAR_M,
            minimum=0.0,
            maximum=0.2,
        ),
        Param(
            "hang_tolerance_rad",
            "number",
            "centre of mass below the holding hook within, rad",
            HANG_TOLERANCE_RAD,
            exclusive_minimum=0.0,
            maximum=math.pi,
        ),
    )

    @classmethod
    def default_name(cls, params: dict[str, Any]) -> str:
        return f"swing hook holds the bar {params['bar']}?"

    def __init__(
        self,
        name: str,
        bar: str,
        tolerance_m: float = ON_BAR_M,
        hang_tolerance_rad: float = HANG_TOLERANCE_RAD,
    ) -> None:
        super().__init__(name)
        self.bar = bar
        self.tolerance_m = tolerance_m
        self.hang_tolerance_rad = hang_tolerance_rad

    def update(self) -> Status:
        x, support, bar = self._x(), self._support(), self.bb.get(keys.BAR)
        swing = support.other.value
        other = bar + NEIGHBOUR_BARS[self.bar]
        target_yz = self._bar_offset_yz(bar, other)
        if not np.all(np.isfinite(x)) or target_yz is None:
            self.feedback_message = (
                "no valid state estimate" if target_yz is not None else f"no bar {other}"
            )
            return Status.FAILURE
        hook_yz, com_yz = self._pose(support, x)
        both_m = float(np.linalg.norm(hook_yz - target_yz))
        about_support = hang_angle_rad(np.zeros(2), com_yz)
        about_swing = hang_angle_rad(hook_yz, com_yz)
        tol = self.hang_tolerance_rad
        ok = both_m > self.tolerance_m and abs(about_swing) <= tol < abs(about_support)
        if both_m <= self.tolerance_m:
            verdict = f"both hooks on bars ({swing} {both_m:.3f} m from bar {other})"
        elif ok:
            verdict = f"{swing} holds bar {other}, {support.value} has let go of bar {bar}"
        elif abs(about_support) <= tol:
            verdict = f"{support.value} holds bar {bar}"
        else:
            verdict = "neither hook has the centre of mass below it (off the ladder, or swinging?)"
        self.feedback_message = (
            f"{verdict}: centre of mass {about_support:+.2f} rad from the vertical below "
            f"{support.value}, {about_swing:+.2f} rad below {swing}"
        )
        return Status.SUCCESS if ok else Status.FAILURE


class Settled(AcromonkBehaviour):
    """SUCCESS when both joint rates have stayed below ``rate_rad_s`` for ``hold_s``.

    The hold tells rest from the turning point of a swing, where both rates also pass
    through small values. Calm ticks count while the node is ticked every control period
    (inside a ``failure_is_running`` wait it is re-initialised each tick).
    """

    DOC: ClassVar[str] = "Condition: both joint rates below rate_rad_s for hold_s."
    PARAMETERS: ClassVar[tuple[Param, ...]] = (
        Param("rate_rad_s", "number", "rest threshold, rad/s", 0.2, exclusive_minimum=0.0, **RATE),
        Param("hold_s", "number", "how long they must stay below, s", 0.0, **PAUSE),
    )

    @classmethod
    def default_name(cls, params: dict[str, Any]) -> str:
        return "settled?"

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

    DOC: ClassVar[str] = "Condition: blackboard key <op> value (e.g. /mission/bar >= 5)."
    PARAMETERS: ClassVar[tuple[Param, ...]] = (
        Param("key", "string", "namespaced key such as /mission/bar"),
        Param("op", "string", "comparison", "==", tuple(OPERATORS)),
        Param(
            "value",
            "number",
            "right-hand side",
            minimum=-MAX_CHECK_VALUE,
            maximum=MAX_CHECK_VALUE,
        ),
    )
    CHECK: ClassVar[NodeCheck] = staticmethod(check_comparison)

    @classmethod
    def default_name(cls, params: dict[str, Any]) -> str:
        return f"{params['key']} {params['op']} {params['value']}?"

    def __init__(self, name: str, key: str, op: str, value: float) -> None:
        super().__init__(name=name)
        self.key, self.op, self.value = key, op, value
        self.bb = self.attach_blackboard_client(name=name)
        self.bb.register_key(key=key, access=Access.READ)

    def update(self) -> Status:
        current = self.bb.get(self.key)
        self.feedback_message = f"{self.key} = {current}"
        return Status.SUCCESS if OPERATORS[self.op](current, self.value) else Status.FAILURE
