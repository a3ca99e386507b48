"""Nodes that move the elbow: releases BR/FR, swings ZB/ZF/BF/FB, catches FC/BC, idling.

Torques are the pinned model's ``u`` of the current support, anticlockwise positive; the
pinned coordinates mean the same world geometry for either support, so the signs below
hold for both arms (the runner applies the motor's sign).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
from py_trees.common import Access, Status

from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.base import AcromonkBehaviour
from acromonk_bt.behaviors.conditions import (
    NEIGHBOUR_BARS,
    ON_BAR_M,
    SEAT_TOLERANCE_M,
    SEAT_WINDOW_S,
    LadderNode,
    SeatWindow,
)
from acromonk_bt.behaviors.controllers import make_controller
from acromonk_bt.behaviors.params import ANGLE, DURATION, PAUSE, RATE, Param
from acromonk_bt.behaviors.validation import NodeCheck, check_swing
from acromonk_bt.control.base import DEFAULT_TORQUE_LIMIT_NM, Controller
from acromonk_bt.control.plans import gap_plan_paths, gap_plans_folder, load_plan, plan_support
from acromonk_bt.control.rollout import DEFAULT_CONTROL_RATE_HZ
from acromonk_bt.hook_shell import shell_gap_m, shell_rest_yz
from acromonk_bt.hooks import SHELL_RADIUS_M, HookGeometry, MeshHooks
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import PinnedModel, RobotModel, Support, switch_support
from acromonk_bt.trajectory import Trajectory

log = logging.getLogger(__name__)

SWINGS = ("ZB", "ZF", "BF", "FB")
# The catch's seat phase (Catch): how long a hook the push held out of its groove gets to
# drop in at zero torque, and the push that seats one that does not (measured: see
# docs/trees.md, "The catch's seat phase").
SETTLE_S = 0.2
SEAT_TORQUE_NM = 1.5
SEAT_PUSH_S = 0.1
SEAT_PUSHES = 3
# A hook resting on top of its bar reads its groove 16-19 mm above the bar's centre (the
# scene's ground truth, paper_ladder's last landing); one beside its groove 0-5 mm.
ON_TOP_M = 0.010


@dataclass(frozen=True)
class ReleaseProfile:
    """A release: ``kick_torque_nm`` for ``kick_s`` (shorter if ``kick_travel_rad`` is set:
    until the elbow has turned that far from its start angle in the kick's direction), then
    ``torque_nm`` until the elbow velocity passes ``velocity_threshold_rad_s`` (no earlier
    than ``min_duration_s``) and, if ``elbow_travel_rad`` is set, the elbow has also turned
    that far past its start angle in the direction of ``torque_nm``."""

    torque_nm: float
    min_duration_s: float
    velocity_threshold_rad_s: float
    timeout_s: float
    kick_torque_nm: float = 0.0
    kick_s: float = 0.0
    kick_travel_rad: float | None = None
    elbow_travel_rad: float | None = None
    # hanging from hook_2 under an actuation delay, if it differs
    delayed_hook_2_kick_travel_rad: float | None = None

    def kick_travel_for(self, support: Support, delayed: bool) -> float | None:
        """The kick's travel hanging from ``support``, with or without an actuation delay."""
        if (
            delayed
            and support is Support.HOOK_2
            and self.delayed_hook_2_kick_travel_rad is not None
        ):
            return self.delayed_hook_2_kick_travel_rad
        return self.kick_travel_rad


def _backend_timing(setup_kwargs: dict[str, object]) -> tuple[float, float]:
    """(control period s, actuation delay s) the runner hands every node's ``setup``
    (default 300 Hz, no delay)."""
    period_s = setup_kwargs.get("control_period_s", 1.0 / DEFAULT_CONTROL_RATE_HZ)
    delay_s = setup_kwargs.get("actuation_delay_s", 0.0)
    assert isinstance(period_s, float) and isinstance(delay_s, float)
    return period_s, delay_s


# BR: the paper's values (Sec. III-B). FR: the paper gives only the shape (a high negative
# kick, then a lower sustained positive torque); the robot's log (FB_pd_1x_) has -3.5 N m
# for ~0.05 s, then +3 N m. With both hooks seated the robot is a rigid triangle whose elbow
# torque cannot lift the front hook: it only squeezes the hooks. The kick pushes the
# support hook back off its bar (the robot's log shows the same hop), the robot hangs for a
# moment from the front hook, and the sustained torque swings the support hook back into
# its groove while it throws the front hook up and off. The kick ends once the elbow has
# opened 0.07 rad, the release once the elbow has closed 0.1 rad past its start (the
# authors' x_FR0 has sigma 0.002 rad in q2: their release ended on the elbow angle). Both at
# the motor's 3.5 N m. Under an actuation delay (the virtual robot's one period) the kick
# ends on the angle the elbow will have when the torque takes effect, at the measured rate,
# its last tick the kick's and the sustain's mean over the period, and hanging from hook_2
# (the heavy motor arm in front) at 0.08 rad: once the support hook breaks free the elbow
# turns 0.02 rad a tick, and a kick one tick long threw both hooks off (0.075 kept hook_2's
# support hook more often under torque noise but flew no better on the virtual robot:
# docs/trees.md, "hook_2's kick under the delay"). With no delay the
# kick ends on the first reading past the angle: the mean tick there took backward_3x's pd
# from 8 to 5 of 10 missions. From 0-1 s at rest in F (seeds 0-19) this frees hook_1's front hook in
# 20 of 20 starts and hook_2's in 19 of 20, with or without one period of delay
# (docs/trees.md, "FR"); a jammed release times out after 0.3 s and the tree retries it
# (trees/lib/brachiation.yaml).
RELEASE_PROFILES = {
    "BR": ReleaseProfile(
        torque_nm=2.5, min_duration_s=0.05, velocity_threshold_rad_s=1.45, timeout_s=1.0
    ),
    "FR": ReleaseProfile(
        torque_nm=3.5,
        min_duration_s=0.05,
        velocity_threshold_rad_s=1.0,
        timeout_s=0.3,
        kick_torque_nm=-3.5,
        kick_s=0.12,
        kick_travel_rad=0.07,
        elbow_travel_rad=0.1,
        delayed_hook_2_kick_travel_rad=0.08,
    ),
}


def _release_param(field: str, doc: str, **bounds: Any) -> Param:
    """A release parameter whose default (null) is the kind's profile value."""
    br, fr = (getattr(RELEASE_PROFILES[k], field) for k in ("BR", "FR"))
    return Param(
        field, "number", f"{doc} (default BR {br}, FR {fr})", None, nullable=True, **bounds
    )


class Release(AcromonkBehaviour):
    """Lift the swing hook off its bar (BR: the bar behind, FR: the bar ahead).

    SUCCESS once the kick is over and the elbow velocity dq2 exceeds the threshold after
    the minimum time (and the elbow has turned ``elbow_travel_rad``, if set: an angle the
    encoder measures, no estimated shoulder needed), FAILURE after ``timeout_s``.
    """

    DOC: ClassVar[str] = (
        "Lift the swing hook off its bar: BR (bar behind, before BF) or FR (bar ahead, "
        "before FB). Kick torque for kick_s, then torque_nm; SUCCESS once dq2 exceeds "
        "the threshold (and the elbow has turned elbow_travel_rad, if set) after "
        "min_duration_s and the kick; FAILURE after timeout_s."
    )
    PARAMETERS: ClassVar[tuple[Param, ...]] = (
        Param("kind", "string", "BR or FR", choices=("BR", "FR")),
        _release_param("torque_nm", "sustained elbow torque, N m", torque=True),
        _release_param("min_duration_s", "least time at the torque, s", **PAUSE),
        _release_param("velocity_threshold_rad_s", "dq2 that means released, rad/s", **RATE),
        _release_param("timeout_s", "give up after, s", **DURATION),
        _release_param("kick_torque_nm", "initial torque, N m", torque=True),
        _release_param("kick_s", "initial torque's longest duration, s", **PAUSE),
        _release_param(
            "kick_travel_rad",
            "elbow turn in the kick's direction that ends it, rad; FR from hook_2 delayed: 0.08",
            **ANGLE,
        ),
        _release_param(
            "elbow_travel_rad", "elbow turn past its start angle that means released, rad", **ANGLE
        ),
    )
    commands_elbow = True

    @classmethod
    def default_name(cls, params: dict[str, Any]) -> str:
        return params["kind"]

    def __init__(self, name: str, kind: str, **overrides: float | None) -> None:
        super().__init__(name)
        base = RELEASE_PROFILES[kind]
        values = {k: v for k, v in overrides.items() if v is not None}
        if "kick_travel_rad" in values:  # a travel asked for holds on either support
            values["delayed_hook_2_kick_travel_rad"] = values["kick_travel_rad"]
        self.kind = kind
        self.profile = ReleaseProfile(**{**base.__dict__, **values})
        self._t0_s = 0.0
        self._q2_start_rad = 0.0
        self._kicking = False
        self._delay_s = 0.0
        self._period_s = 1.0 / DEFAULT_CONTROL_RATE_HZ
        self._kick_travel_rad: float | None = None

    def setup(self, **kwargs: object) -> None:
        """The backend's actuation delay (the runner's; default none): the kick's end is
        decided on the elbow angle when the next torque takes effect."""
        self._period_s, self._delay_s = _backend_timing(kwargs)

    def initialise(self) -> None:
        self._t0_s = self._time_s()
        self._q2_start_rad = float(self._x()[1])
        self._kicking = self.profile.kick_s > 0.0
        delayed = self._delay_s > 0.0
        self._kick_travel_rad = self.profile.kick_travel_for(self._support(), delayed)

    def _travel_rad(self, x: np.ndarray, torque_nm: float) -> float:
        """How far the elbow has turned from its start angle in the direction of a torque."""
        return math.copysign(1.0, torque_nm) * (x[1] - self._q2_start_rad)

    def _released(self, x: np.ndarray) -> bool:
        p = self.profile
        if x[3] <= p.velocity_threshold_rad_s:
            return False
        return p.elbow_travel_rad is None or self._travel_rad(x, p.torque_nm) >= p.elbow_travel_rad

    def update(self) -> Status:
        p = self.profile
        elapsed_s = self._time_s() - self._t0_s
        if elapsed_s >= p.timeout_s:
            self.feedback_message = f"hook still on the bar after {p.timeout_s} s"
            return Status.FAILURE
        x = self._x()
        torque_nm = self._kick_torque_nm(x, elapsed_s) if self._kicking else p.torque_nm
        if not self._kicking and elapsed_s >= p.min_duration_s and self._released(x):
            self.feedback_message = f"released at q2 = {x[1]:.2f} rad, dq2 = {x[3]:.2f} rad/s"
            return Status.SUCCESS
        self._command(torque_nm)
        return Status.RUNNING

    def _kick_torque_nm(self, x: np.ndarray, elapsed_s: float) -> float:
        """This tick's torque while kicking. It acts from _delay_s after the reading for one
        period; the kick ends where the elbow, turning on at its measured rate, reaches
        kick_travel_rad (or at kick_s). Under a delay, within the period the tick's torque
        is the kick's and the sustained torque's mean over it, so the kick's impulse ends
        on the predicted angle, not on the tick after it; with none, the kick lasts until
        the reading that has passed the angle."""
        p = self.profile
        start_s = elapsed_s + self._delay_s
        fraction = (p.kick_s - start_s) / self._period_s
        end_rad = self._kick_travel_rad
        if end_rad is not None:
            rate = math.copysign(1.0, p.kick_torque_nm) * x[3]
            travel = self._travel_rad(x, p.kick_torque_nm) + rate * self._delay_s
            if rate > 0.0:
                fraction = min(fraction, (end_rad - travel) / (rate * self._period_s))
            elif travel >= end_rad:
                fraction = 0.0
        if fraction >= 1.0 or (fraction > 0.0 and self._delay_s == 0.0):
            return p.kick_torque_nm
        self._kicking = False
        fraction = max(fraction, 0.0)
        return fraction * p.kick_torque_nm + (1.0 - fraction) * p.torque_nm


class Swing(AcromonkBehaviour):
    """Track the plan of one swing (ZB, ZF, BF, FB) with a controller; SUCCESS at its end.

    Each support has its own plan and controller instance: by default the shipped
    ``trajectories/<behavior>.<support>.csv`` (``plan: hook_1`` flies hook_1's plan for
    both, the authors' approach), or ``trajectory``, in which ``{support}`` is replaced.
    With ``gap_plans`` (a folder) the swing from support bar k flies the plan made for the
    gaps around bar k (control.plans: ``<behavior>.<behind>-<ahead>mm.<support>.csv``),
    one per bar of the ladder, chosen from ``/mission/bar`` when the swing starts.

    With ``hold_s`` > 0 the swing then holds the plan's final elbow angle (PD, the
    support's gains) for up to ``hold_s``: the plans end with the hook above the target bar
    moving down on the support arm's arc, so the hook reaches the bar whether the support
    arm's swing (unactuated) runs early or late. The swing ends as soon as the swing hook's
    shell touches the target bar (estimated state and kinematics, never ground truth),
    within ``touch_m`` of it, once the elbow is within ``hold_tolerance_rad`` of the final
    angle. Touching before the plan's end, the hold (PD) of a plan tracker follows the plan's
    elbow to its end rather than step to the final angle (a controller on its own clock, the
    RL policy, holds the final angle): under the actuation delay the hook_1 BF touches
    ~0.13 s early, 0.1 rad from the final angle, and the step slammed the elbow shut at the
    torque limit, a landing that pulled the old support hook out of its groove. Following
    the plan, the hook comes down slowly and can stop on top of the bar ahead with the elbow
    0.02 rad short of the final angle (irregular_ladder, pd seed 1: groove 13.6 mm above the
    bar, q2 1.582 against the plan's 1.563 rad), where the catch's 0.8 N m does not slide it
    in: irregular_ladder sets ``hold_tolerance_rad`` 0.01 so the hold pushes on.

    A controller that flies without a plan (``controller: rl``) flies for its own horizon
    (the policy's training episodes) instead of the plan's duration, and ends the swing
    itself once it reaches q_F (its episodes ended there; the catch follows).
    """

    DOC: ClassVar[str] = "Track the plan of a swing with a controller; SUCCESS at the plan's end."
    PARAMETERS: ClassVar[tuple[Param, ...]] = (
        Param("behavior", "string", "which swing", choices=SWINGS),
        Param("controller", "string", "controller name (pd, tvlqr, ...)", "pd"),
        Param(
            "trajectory",
            "path",
            "plan CSV; '{support}' is replaced by hook_1/hook_2 "
            "(default trajectories/<behavior>.<support>.csv)",
            None,
            nullable=True,
        ),
        Param(
            "plan",
            "string",
            "own: each support flies its own plan; hook_1: hook_1's plan for both",
            "own",
            ("own", "hook_1"),
        ),
        Param(
            "torque_limit_nm",
            "number",
            "controller saturation, N m (default: the lower of 3 and motor_limit_nm)",
            DEFAULT_TORQUE_LIMIT_NM,
            exclusive_minimum=0.0,
            torque=True,
        ),
        Param("recovery", "boolean", "count this swing as a recovery", False),
        Param(
            "hold_s",
            "number",
            "after the plan, hold its final elbow angle (PD) up to this long, s",
            0.0,
            **PAUSE,
        ),
        Param(
            "touch_m",
            "number",
            "with hold_s > 0: end when the hook shell is this close to the target bar",
            0.002,
            minimum=0.0,
            maximum=0.1,
        ),
        Param(
            "hold_tolerance_rad",
            "number",
            "touching before the plan's end: hold until q2 is this close to its end",
            0.02,
            **ANGLE,
        ),
        Param(
            "gap_plans",
            "string",
            "folder of per-gap plans <behavior>.<behind>-<ahead>mm.<support>.csv, "
            "absolute or under trajectories/ (empty: the plans for 0.34 m)",
            "",
        ),
    )
    CHECK: ClassVar[NodeCheck] = staticmethod(check_swing)
    commands_elbow = True

    @classmethod
    def default_name(cls, params: dict[str, Any]) -> str:
        return f"{params['behavior']} ({params['controller']})"

    def __init__(
        self,
        name: str,
        behavior: str,
        controller: str = "pd",
        trajectory: str | None = None,
        plan: str = "own",
        torque_limit_nm: float = DEFAULT_TORQUE_LIMIT_NM,
        recovery: bool = False,
        hold_s: float = 0.0,
        touch_m: float = 0.002,
        hold_tolerance_rad: float = 0.02,
        gap_plans: str = "",
    ) -> None:
        super().__init__(name)
        self.behavior = behavior
        self.controller_name = controller
        self.trajectory_template = trajectory
        self.hook_1_plan_for_both = plan == "hook_1"
        self.torque_limit_nm = torque_limit_nm
        self.recovery = recovery
        self.hold_s = hold_s
        self.touch_m = touch_m
        self.hold_tolerance_rad = hold_tolerance_rad
        self.gap_plans = gap_plans
        self.target_step = 1 if behavior.endswith("F") else -1
        for key in (keys.SWINGS, keys.ACTIVE_SWING, keys.RECOVERIES):
            self.bb.register_key(key=key, access=Access.WRITE)
        self.bb.register_key(key=keys.BAR, access=Access.READ)
        # keyed by (support bar, support); the bar is None when one plan serves every bar
        self._plans: dict[tuple[int | None, Support], Trajectory] = {}
        self._controllers: dict[tuple[int | None, Support], Controller] = {}
        self._holds: dict[tuple[int | None, Support], Controller] = {}
        self._pinned: dict[Support, PinnedModel] = {}
        self._active: Controller | None = None
        self._hold: Controller | None = None
        self._plan: Trajectory | None = None
        self._t0_s = 0.0
        self._record: keys.SwingRecord | None = None
        self._bars_y_m = np.zeros(0)
        self._bar_radius_m = 0.0
        self._shell_rest_yz = np.zeros((0, 2))
        self._shell_reach_m = 0.0
        self._target_yz: np.ndarray | None = None
        self._touched = False

    def _plan_files(self, ladder: Ladder) -> dict[tuple[int | None, Support], Path | None]:
        """Each (support bar, support)'s plan file; None: the shipped plan of the support."""
        if self.gap_plans:
            folder = gap_plans_folder(self.gap_plans)
            return dict(gap_plan_paths(folder, self.behavior, ladder, self.hook_1_plan_for_both))
        if self.trajectory_template is None:
            return {(None, support): None for support in Support}
        return {
            (None, support): Path(
                self.trajectory_template.format(
                    support=plan_support(support, self.hook_1_plan_for_both).value
                )
            )
            for support in Support
        }

    def setup(self, **kwargs: object) -> None:
        """Load every plan and build its controllers (file I/O, gain solves), for the
        backend's control period and actuation delay (the runner's; default 300 Hz, none)."""
        model, ladder = kwargs["model"], kwargs["ladder"]
        assert isinstance(model, RobotModel) and isinstance(ladder, Ladder)
        period_s, delay_s = _backend_timing(kwargs)
        timing = {"control_period_s": period_s, "actuation_delay_s": delay_s}
        self._bars_y_m = np.asarray(ladder.bar_positions_m, dtype=float)
        self._bar_radius_m = ladder.radius_m
        hook = kwargs.get("hook")  # the scene's hooks (None: the hand-made chain)
        assert hook is None or isinstance(hook, (HookGeometry, MeshHooks))
        self._shell_rest_yz = shell_rest_yz(model, ladder.radius_m, hook)
        # no part of the shell's surface is farther than this from the groove
        self._shell_reach_m = float(np.max(np.hypot(*self._shell_rest_yz.T))) + SHELL_RADIUS_M
        for key, path in self._plan_files(ladder).items():
            support = key[1]
            plan = (
                load_plan(self.behavior, support, self.hook_1_plan_for_both)
                if path is None
                else Trajectory.from_csv(path)
            )
            controller = make_controller(
                self.controller_name,
                model,
                support,
                self.hook_1_plan_for_both,
                self.torque_limit_nm,
                **timing,
            )
            controller.reset(plan)  # any per-plan solve (TVLQR gains) happens here, once
            self._plans[key] = plan
            self._controllers[key] = controller
            self._pinned[support] = model.pinned(support)
            if self.hold_s > 0.0:
                hold = make_controller(
                    "pd", model, support, self.hook_1_plan_for_both, self.torque_limit_nm, **timing
                )
                hold.reset(plan)
                self._holds[key] = hold

    def initialise(self) -> None:
        support = self._support()
        bar = self.bb.get(keys.BAR)
        key = (bar if self.gap_plans else None, support)
        self._t0_s = self._time_s()
        self._touched = False
        self._plan = self._plans.get(key)
        self._active = self._controllers.get(key)
        self._hold = self._holds.get(key)
        if self._plan is None:
            self.feedback_message = f"no {self.behavior} plan for the gaps at bar {bar}"
            return
        assert self._active is not None
        self._active.reset(self._plan)
        if self._hold is not None:
            self._hold.reset(self._plan)
        target = bar + self.target_step
        self._target_yz = None
        if 0 <= target < self._bars_y_m.size and 0 <= bar < self._bars_y_m.size:
            self._target_yz = np.array([self._bars_y_m[target] - self._bars_y_m[bar], 0.0])
        records: list[keys.SwingRecord] = self.bb.get(keys.SWINGS)
        self._record = keys.SwingRecord(
            behavior=self.behavior,
            controller=self.controller_name,
            support=support.value,
            recovery=self.recovery,
            start_time_s=self._t0_s,
        )
        records.append(self._record)
        self.bb.set(keys.ACTIVE_SWING, len(records) - 1)
        if self.recovery:
            self.bb.set(keys.RECOVERIES, self.bb.get(keys.RECOVERIES) + 1)

    def _touching(self, x: np.ndarray) -> bool:
        """The swing hook's shell within ``touch_m`` of the target bar, its groove above the
        bar's centre (estimated state): arriving, not passing the bar on the way up."""
        if self._target_yz is None or self.hold_s <= 0.0:
            return False
        if not all(map(math.isfinite, x.tolist())):
            return False
        pinned = self._pinned[self._support()]
        groove_y, groove_z = pinned.frame_position(pinned.swing_hook, x[:2]).tolist()
        target_y, target_z = self._target_yz.tolist()
        if groove_z <= target_z:
            return False
        # far from the bar (most ticks) the shell cannot touch it: skip the shell's points
        far_m = math.hypot(groove_y - target_y, groove_z - target_z) - self._shell_reach_m
        if far_m - self._bar_radius_m > self.touch_m:
            return False
        gap = shell_gap_m(pinned, x, self._shell_rest_yz, self._target_yz, self._bar_radius_m)
        return gap <= self.touch_m

    def update(self) -> Status:
        if self._plan is None:
            return Status.FAILURE
        assert self._active is not None
        t_s = self._time_s() - self._t0_s
        x = self._x()
        if self._active.finished:  # the RL policy reached q_F: its swing ends there
            return Status.SUCCESS
        horizon_s = self._active.horizon_s
        duration_s = self._plan.duration_s if horizon_s is None else horizon_s
        touching = self._touched = self._touched or self._touching(x)
        # the landing needs the final elbow angle (an early arrival: the support arm ahead
        # of the plan; a late elbow): hold it, and hand over once the elbow is there
        settled = abs(x[1] - self._plan.xf[1]) <= self.hold_tolerance_rad
        if t_s >= duration_s + self.hold_s or (touching and settled):
            return Status.SUCCESS
        if touching or t_s >= duration_s:
            assert self._hold is not None
            # a plan tracker touching early follows the plan's elbow to its end; a controller
            # on its own clock (the RL policy) holds the final angle
            t_s = min(t_s, self._plan.duration_s) if horizon_s is None else self._plan.duration_s
            u_nm = self._hold.torque(t_s, x)
        else:
            u_nm = self._active.torque(t_s, x)
        self._command(u_nm, self._plan.state(t_s), self._plan.input(t_s))
        return Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        super().terminate(new_status)
        if self._record is not None:
            self._record.completed = new_status == Status.SUCCESS
            self._record.end_time_s = self._time_s()
            self._record = None
            self.bb.set(keys.ACTIVE_SWING, -1)


CATCH_BARS = {"FC": "ahead", "BC": "behind"}
# A catch pushes the hooks apart, its hook onto its bar: FC (bar ahead) closes the elbow,
# negative; BC (bar behind) opens it, positive. The seat push's "apart" (_seat_push_nm).
CATCH_SIGNS = {kind: -float(NEIGHBOUR_BARS[bar]) for kind, bar in CATCH_BARS.items()}


class Catch(LadderNode):
    """The paper's catch, then a seat phase: SUCCESS only once the hook is seated on its bar.

    The paper's catch idles ``idle_s`` for the hook to reach the bar, then pushes it into
    the groove: FC (front bar) with ``-torque_nm``, BC (back bar, the mirror image) with
    ``+torque_nm``, for ``duration_s`` (0.1 s idle, 0.8 N m for 0.1 s).

    The seat phase judges, from the estimated state and the kinematics, the swing hook's
    mean offset from its bar over the last ``seat_window_s`` (``at_fixed_point``'s seat
    test): the estimate pins the support hook's groove on its bar's centre, so either hook
    out of its groove shows as that offset. Within ``seat_tolerance_m`` at the end of the
    paper's push, or at zero torque within ``settle_s`` after it (a hook the push held out
    of its groove drops in): SUCCESS. Else it pushes at ``seat_torque_nm``, the hooks apart
    or together as the offset says (``_seat_push_nm``), until the hook is seen in its
    groove (one tick's offset within the tolerance: held on, the push can lift the other
    hook off its bar) or for at most ``seat_push_s``, and watches for ``settle_s`` again,
    up to ``seat_pushes`` times; then FAILURE, saying where the hook is. A hook farther
    than ``missed_m`` from its bar after a watch has missed it: FAILURE at once, no push
    (the recovery follows). ``bar`` names the bar the hook is seated on when it is not the
    catch's own (FC: ahead, BC: behind), as when FC's torque re-seats the back hook. Each
    seat phase is a ``CatchRecord`` on ``/catch/records`` (the run report's ``catches``).
    """

    DOC: ClassVar[str] = (
        "Idle idle_s, push the hook into the groove with torque_nm for duration_s (FC: "
        "negative, BC: positive); then, until the hook is seated on its bar (estimated "
        "state, at_fixed_point's seat test), watch settle_s at zero torque and push "
        "seat_torque_nm until it is in (at most seat_push_s), up to seat_pushes times; "
        "FAILURE if it is not."
    )
    PARAMETERS: ClassVar[tuple[Param, ...]] = (
        Param("kind", "string", "FC or BC", choices=("FC", "BC")),
        Param("idle_s", "number", "pause before pushing, s", 0.1, **PAUSE),
        Param(
            "torque_nm",
            "number",
            "push magnitude, N m (default: the lower of 0.8 and motor_limit_nm)",
            0.8,
            minimum=0.0,
            torque=True,
        ),
        Param("duration_s", "number", "push duration, s", 0.1, **PAUSE),
        Param(
            "bar",
            "string",
            "the bar the hook is seated on (default: FC ahead, BC behind)",
            None,
            tuple(NEIGHBOUR_BARS),
            nullable=True,
        ),
        Param(
            "seat_tolerance_m",
            "number",
            "seated: the hook's mean offset from its bar at most, m",
            SEAT_TOLERANCE_M,
            minimum=0.0,
            maximum=0.1,
        ),
        Param(
            "seat_window_s",
            "number",
            "the seat test's mean over the last, s",
            SEAT_WINDOW_S,
            exclusive_minimum=0.0,
            maximum=1.0,
        ),
        Param("settle_s", "number", "zero torque for the hook to drop in, s", SETTLE_S, **PAUSE),
        Param(
            "seat_torque_nm",
            "number",
            "seat push magnitude, N m (the hooks apart or together, as the offset says)",
            SEAT_TORQUE_NM,
            minimum=0.0,
            torque=True,
        ),
        Param("seat_push_s", "number", "seat push's longest duration, s", SEAT_PUSH_S, **PAUSE),
        Param("seat_pushes", "integer", "seat pushes at most", SEAT_PUSHES, minimum=0, maximum=10),
        Param(
            "missed_m",
            "number",
            "farther than this from its bar the hook missed it: FAILURE, no push, m",
            ON_BAR_M,
            minimum=0.0,
            maximum=1.0,
        ),
    )
    commands_elbow = True

    @classmethod
    def default_name(cls, params: dict[str, Any]) -> str:
        return params["kind"]

    def __init__(
        self,
        name: str,
        kind: str,
        idle_s: float = 0.1,
        torque_nm: float = 0.8,
        duration_s: float = 0.1,
        bar: str | None = None,
        seat_tolerance_m: float = SEAT_TOLERANCE_M,
        seat_window_s: float = SEAT_WINDOW_S,
        settle_s: float = SETTLE_S,
        seat_torque_nm: float = SEAT_TORQUE_NM,
        seat_push_s: float = SEAT_PUSH_S,
        seat_pushes: int = SEAT_PUSHES,
        missed_m: float = ON_BAR_M,
    ) -> None:
        super().__init__(name)
        self.kind = kind
        self.idle_s = idle_s
        self.torque_nm = CATCH_SIGNS[kind] * abs(torque_nm)
        self.duration_s = duration_s
        self.bar_step = NEIGHBOUR_BARS[bar or CATCH_BARS[kind]]
        self.seat_tolerance_m = seat_tolerance_m
        self.settle_s = settle_s
        self.seat_torque_nm = abs(seat_torque_nm)
        self.seat_push_s = seat_push_s
        self.seat_pushes = seat_pushes
        self.missed_m = missed_m
        self.bb.register_key(key=keys.CATCHES, access=Access.WRITE)
        self._window = SeatWindow(seat_window_s)
        self._t0_s = 0.0
        self._bar = 0
        self._watch_since_s = math.nan  # the current zero-torque watch began
        self._push_since_s = math.nan  # the current seat push began (NaN: not pushing)
        self._push_nm = 0.0  # the current seat push's torque
        self._record: keys.CatchRecord | None = None

    def initialise(self) -> None:
        self._t0_s = self._time_s()
        self._bar = self.bb.get(keys.BAR)
        self._window.clear()
        self._watch_since_s = self._push_since_s = math.nan
        self._record = None

    def _seat_push_nm(self, offset_yz: np.ndarray) -> float:
        """The seat push for the hook's mean offset from its seat: the hooks apart (the hook
        short of its seat, or on top of its bar: more than ``ON_TOP_M`` above it) or
        together (beyond it: the hooks farther apart than their bars, as when the support
        hook has slid out behind its groove, which also reads a few mm above). Apart is the
        elbow's closing for a hook on the bar ahead (FC's direction), its opening for one on
        the bar behind (BC's): measured in the scene, FC's torque moves the front hook
        forward and the support hook back."""
        beyond = float(offset_yz[0]) * self.bar_step > 0.0
        on_top = float(offset_yz[1]) > ON_TOP_M
        apart_nm = -self.bar_step * self.seat_torque_nm
        return -apart_nm if beyond and not on_top else apart_nm

    def _begin_seat_phase(self, now_s: float) -> keys.CatchRecord:
        record = keys.CatchRecord(kind=self.kind, seat_start_s=now_s)
        records: list[keys.CatchRecord] = self.bb.get(keys.CATCHES)
        records.append(record)
        self._record = record
        self._watch_since_s = now_s
        return record

    def update(self) -> Status:
        now_s = self._time_s()
        elapsed_s = now_s - self._t0_s
        if elapsed_s < self.idle_s:
            self._command(0.0)
            return Status.RUNNING
        x, support, bar = self._x(), self._support(), self._bar
        target = bar + self.bar_step
        offset_yz = self._hook_offset_yz(support, x, bar, target)
        if offset_yz is None or not np.all(np.isfinite(x)):
            self.feedback_message = (
                f"no bar {target}" if offset_yz is None else "no valid state estimate"
            )
            return Status.FAILURE
        if elapsed_s < self.idle_s + self.duration_s:  # the paper's push: the first window
            self._window.add(now_s, offset_yz)
            self._command(self.torque_nm)
            return Status.RUNNING
        record = self._record or self._begin_seat_phase(now_s)
        if not math.isnan(self._push_since_s):
            # a push ends as soon as the hook is in (held on, it can lift the other hook
            # off its bar), or after seat_push_s
            in_groove = float(np.linalg.norm(offset_yz)) <= self.seat_tolerance_m
            if now_s - self._push_since_s < self.seat_push_s and not in_groove:
                self._command(self._push_nm)
                return Status.RUNNING
            record.pushes.append((self._push_since_s, now_s))
            self._push_since_s = math.nan
            self._window.clear()  # judged at zero torque: the push may hold it out
            self._watch_since_s = now_s
        dist_m = record.offset_m = self._window.add(now_s, offset_yz)
        hook = f"{support.other.value} {dist_m:.3f} m from its seat on bar {target}"
        if self._window.full(now_s) and dist_m <= self.seat_tolerance_m:
            record.seated = True
            self.feedback_message = f"seated: {hook} after {len(record.pushes)} seat pushes"
            return Status.SUCCESS
        if now_s - self._watch_since_s < self.settle_s:
            self.feedback_message = f"{hook}, watching"
            self._command(0.0)
            return Status.RUNNING
        if dist_m > self.missed_m:  # not on its bar: nothing to push home
            self.feedback_message = (
                f"the hook missed its bar: {hook} (a hook on its bar is within "
                f"{self.missed_m:g} m; {self._where(support, x, bar)})"
            )
            return Status.FAILURE
        if len(record.pushes) < self.seat_pushes:
            self._push_since_s = now_s
            self._push_nm = self._seat_push_nm(self._window.mean_yz)
            self.feedback_message = f"{hook}, pushing it home"
            self._command(self._push_nm)
            return Status.RUNNING
        self.feedback_message = (
            f"hook not seated after {len(record.pushes)} seat pushes of "
            f"{self.seat_torque_nm:g} N m: {hook} (mean over the last "
            f"{self._window.window_s:g} s; seated needs <= {self.seat_tolerance_m:g} m; "
            f"{self._where(support, x, bar)})"
        )
        return Status.FAILURE

    def terminate(self, new_status: Status) -> None:
        super().terminate(new_status)
        record = self._record
        if record is not None and math.isnan(record.end_time_s):
            if not math.isnan(self._push_since_s):  # preempted mid-push
                record.pushes.append((self._push_since_s, self._time_s()))
            record.end_time_s = self._time_s()
            self._record = None


class Idle(AcromonkBehaviour):
    """Zero torque for ``duration_s``, e.g. the pause between swings; then SUCCESS."""

    DOC: ClassVar[str] = "Zero torque for duration_s, then SUCCESS."
    PARAMETERS: ClassVar[tuple[Param, ...]] = (Param("duration_s", "number", "pause, s", **PAUSE),)
    commands_elbow = True

    @classmethod
    def default_name(cls, params: dict[str, Any]) -> str:
        return f"idle {params['duration_s']} s"

    def __init__(self, name: str, duration_s: float) -> None:
        super().__init__(name)
        self.duration_s = duration_s
        self._t0_s = 0.0

    def initialise(self) -> None:
        self._t0_s = self._time_s()

    def update(self) -> Status:
        if self._time_s() - self._t0_s >= self.duration_s:
            return Status.SUCCESS
        self._command(0.0)
        return Status.RUNNING


class SwitchSupport(AcromonkBehaviour):
    """The swing hook holds the bar ahead (``to: F``) or behind (``to: B``): it becomes the
    support. Re-expresses ``/state/x``, updates ``/state/support`` and ``/mission/bar``."""

    DOC: ClassVar[str] = (
        "The swing hook, now on the bar ahead (F) or behind (B), becomes the support."
    )
    PARAMETERS: ClassVar[tuple[Param, ...]] = (Param("to", "string", "F or B", choices=("F", "B")),)

    @classmethod
    def default_name(cls, params: dict[str, Any]) -> str:
        return f"switch support to {params['to']}"

    def __init__(self, name: str, to: str) -> None:
        super().__init__(name)
        self.to = to
        self.step = 1 if to == "F" else -1
        for key in (keys.X, keys.SUPPORT, keys.BAR, keys.SWINGS):
            self.bb.register_key(key=key, access=Access.WRITE)
        self._n_bars = 0

    def setup(self, **kwargs: object) -> None:
        ladder = kwargs["ladder"]
        assert isinstance(ladder, Ladder)
        self._n_bars = ladder.n_bars

    def update(self) -> Status:
        bar = self.bb.get(keys.BAR) + self.step
        if not 0 <= bar < self._n_bars:
            self.feedback_message = f"no bar {bar} on a ladder of {self._n_bars}"
            return Status.FAILURE
        x, support = switch_support(self._x(), self._support())
        self.bb.set(keys.X, x)
        self.bb.set(keys.SUPPORT, support)
        self.bb.set(keys.BAR, bar)
        records: list[keys.SwingRecord] = self.bb.get(keys.SWINGS)
        if records:
            records[-1].caught = True
        self.feedback_message = f"{support.value} on bar {bar}"
        log.info("support switch: %s now holds bar %d", support.value, bar)
        return Status.SUCCESS
