"""The shipped brachiation subtrees in a scripted world: the normal path, a missed catch
recovered through Z -> ZF -> FC, a catch that leaves the robot on the swing hook, repeated
failures, five brachiations in a row, and forward and backward brachiations composed."""

from __future__ import annotations

import numpy as np
import py_trees
import pytest
from py_trees.common import Access, Status

from acromonk_bt.behaviors import actions, keys
from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.model import RobotModel, Support, switch_support
from acromonk_bt.resources import resource_path
from acromonk_bt.trajectory import Trajectory

PERIOD_S = 1.0 / 300.0
PLAN_S = 0.2
LET_GO = "let go"


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


@pytest.fixture(autouse=True)
def short_plans(monkeypatch):
    """Every swing flies a 0.2 s plan; the world script decides where it ends."""
    plan = Trajectory(np.array([0.0, PLAN_S]), np.zeros((2, 4)), np.zeros(2))
    monkeypatch.setattr(actions, "load_plan", lambda behavior, support, both=False: plan)


class ScriptedWorld:
    """Plays the robot: sets /state/x from which leaf is running and how the catches go.

    ``catches`` lists, per catch in order, whether the hook lands on the target bar (True),
    misses (False: the robot hangs in Z), or holds it while the support hook lets go of its
    own (``LET_GO``: the robot hangs from the swing hook, the estimate still pinned at the
    old support).
    """

    def __init__(self, model: RobotModel, mission_text: str, tmp_path, catches: list[bool]):
        path = tmp_path / "mission.yaml"
        path.write_text(mission_text, encoding="utf-8")
        self.mission = load_mission(path)
        self.model = model
        py_trees.blackboard.Blackboard.clear()
        self.tree = self.mission.build()
        for node in self.tree.iterate():
            node.setup(model=model, ladder=self.mission.ladder)
        self.bb = py_trees.blackboard.Client(name="world")
        for key in keys.RUNNER_KEYS:
            self.bb.register_key(key=key, access=Access.WRITE)
        start = self.mission.start
        for key, value in (
            (keys.TIME_S, 0.0),
            (keys.SUPPORT, start.support),
            (keys.BAR, start.support_bar),
            (keys.START_BAR, start.support_bar),
            (keys.SWINGS, []),
            (keys.CATCHES, []),
            (keys.ACTIVE_SWING, -1),
            (keys.RECOVERIES, 0),
        ):
            self.bb.set(key, value)
        self.catches = list(catches)
        self.phases: list[str] = []
        self.x = (
            np.asarray(start.x, dtype=float)
            if start.fixed_point is None
            else self._pose(start.fixed_point.value)
        )

    def _pose(self, point: str) -> np.ndarray:
        if point == "Z":
            return np.zeros(4)
        ladder, bar = self.mission.ladder, self.bb.get(keys.BAR)
        other = bar + (1 if point == "F" else -1)
        target = ladder.bar_yz(other) - ladder.bar_yz(bar)
        q = self.model.pinned(self.bb.get(keys.SUPPORT)).inverse_kinematics(target)
        return np.concatenate([q, np.zeros(2)])

    def _react(self, leaf: str) -> None:
        if not self.phases or self.phases[-1] != leaf:
            self.phases.append(leaf)
            if leaf == "BR":
                self.x = self.x.copy()
                self.x[3] = 2.0  # the hook leaves the bar and the elbow speeds up
            elif leaf == "FR":
                self.x = self.x.copy()
                self.x[1] += 0.15  # the front hook is thrown off: the elbow closes, fast
                self.x[3] = 2.0
            elif leaf in ("FC", "BC"):
                landed = self.catches.pop(0)
                if landed is LET_GO:  # at rest below the swing hook, in the old support's terms
                    self.x = switch_support(np.zeros(4), self.bb.get(keys.SUPPORT).other)[0]
                else:
                    self.x = self._pose("F" if leaf == "FC" else "B") if landed else np.zeros(4)

    def run(self, max_s: float = 20.0) -> Status:
        for _ in range(int(max_s / PERIOD_S)):
            self.bb.set(keys.X, self.x)
            self.bb.set(keys.TORQUE_NM, 0.0)
            self.tree.tick_once()
            if self.tree.status != Status.RUNNING:
                return self.tree.status
            self.x = self.bb.get(keys.X)  # a support switch re-expresses the state
            tip = self.tree.tip()
            self._react(tip.name if tip is not None else "")
            self.bb.set(keys.TIME_S, self.bb.get(keys.TIME_S) + PERIOD_S)
        raise AssertionError(f"still running; phases {self.phases}")


ONE = """
include: [lib/brachiation.yaml]
ladder: {n_bars: 4, spacing_m: 0.34}
start: {fixed_point: B, support_bar: 1}
root: {forward_brachiation: {controller: feedforward}}
"""


def test_shipped_library_is_found_from_any_folder(tmp_path):
    assert resource_path("trees", "lib", "brachiation.yaml").is_file()


def test_a_caught_bf_advances_one_bar_without_recovery(model, tmp_path):
    world = ScriptedWorld(model, ONE, tmp_path, catches=[True])
    assert world.run() == Status.SUCCESS
    assert world.bb.get(keys.BAR) == 2 and world.bb.get(keys.SUPPORT) is Support.HOOK_2
    assert world.bb.get(keys.RECOVERIES) == 0
    (bf,) = world.bb.get(keys.SWINGS)
    assert (bf.behavior, bf.success, bf.recovery) == ("BF", True, False)
    assert [p for p in world.phases if p in ("BR", "BF (feedforward)", "FC")] == [
        "BR",
        "BF (feedforward)",
        "FC",
    ]


def test_a_missed_catch_recovers_through_z_zf_fc_and_still_advances(model, tmp_path):
    world = ScriptedWorld(model, ONE, tmp_path, catches=[False, True])
    assert world.run() == Status.SUCCESS
    assert world.bb.get(keys.BAR) == 2
    assert world.bb.get(keys.RECOVERIES) == 1
    bf, zf = world.bb.get(keys.SWINGS)
    assert (bf.behavior, bf.completed, bf.success) == ("BF", True, False)
    assert (zf.behavior, zf.recovery, zf.success) == ("ZF", True, True)


def test_recovery_swings_fly_the_recovery_controller_tvlqr_unless_told(model, tmp_path):
    """The brachiation's controller flies BF; the ZF from rest flies recovery_controller."""
    world = ScriptedWorld(model, ONE, tmp_path, catches=[False, True])
    assert world.run() == Status.SUCCESS
    assert [(s.behavior, s.controller) for s in world.bb.get(keys.SWINGS)] == [
        ("BF", "feedforward"),
        ("ZF", "tvlqr"),
    ]
    told = ONE.replace("{controller: feedforward}", "{controller: pd, recovery_controller: pd}")
    world = ScriptedWorld(model, told, tmp_path, catches=[False, True])
    assert world.run() == Status.SUCCESS
    assert [s.controller for s in world.bb.get(keys.SWINGS)] == ["pd", "pd"]


def test_recovery_gives_up_after_two_more_misses(model, tmp_path):
    world = ScriptedWorld(model, ONE, tmp_path, catches=[False, False, False])
    assert world.run() == Status.FAILURE
    assert world.bb.get(keys.BAR) == 1 and world.bb.get(keys.RECOVERIES) == 2


def test_forward_5x_ends_on_the_last_bar_even_with_a_recovery(model, tmp_path):
    text = resource_path("trees", "forward_5x.yaml").read_text(encoding="utf-8")
    text = text.replace("controller: pd", "controller: feedforward")
    world = ScriptedWorld(model, text, tmp_path, catches=[True, True, False, True, True, True])
    assert world.run(max_s=60.0) == Status.SUCCESS
    assert world.bb.get(keys.BAR) == 6
    swings = world.bb.get(keys.SWINGS)
    assert [s.behavior for s in swings] == ["BF", "BF", "BF", "ZF", "BF", "BF"]
    assert sum(s.success for s in swings) == 5 and world.bb.get(keys.RECOVERIES) == 1


def test_a_catch_whose_old_support_lets_go_recovers_from_the_hook_that_holds(model, tmp_path):
    """The BF's hook holds bar 2, hook_1 has let go of bar 1: the recovery makes hook_2 the
    support (bar 2) and swings ZB from it onto bar 1, so the brachiation still ends in B
    with the support on bar 2; never a ZF from hook_1, which holds nothing."""
    world = ScriptedWorld(model, ONE, tmp_path, catches=[LET_GO, True])
    assert world.run() == Status.SUCCESS
    assert world.bb.get(keys.BAR) == 2 and world.bb.get(keys.SUPPORT) is Support.HOOK_2
    bf, zb = world.bb.get(keys.SWINGS)
    assert (bf.behavior, bf.support, bf.completed, bf.caught) == ("BF", "hook_1", True, True)
    assert (zb.behavior, zb.support, zb.recovery) == ("ZB", "hook_2", True)


def test_a_backward_catch_whose_old_support_lets_go_swings_zf_from_the_hook_behind(model, tmp_path):
    text = ONE.replace("fixed_point: B, support_bar: 1", "fixed_point: F, support_bar: 2")
    text = text.replace("forward_brachiation", "backward_brachiation")
    world = ScriptedWorld(model, text, tmp_path, catches=[LET_GO, True])
    assert world.run() == Status.SUCCESS
    assert world.bb.get(keys.BAR) == 1 and world.bb.get(keys.SUPPORT) is Support.HOOK_2
    assert [(s.behavior, s.support) for s in world.bb.get(keys.SWINGS)] == [
        ("FB", "hook_1"),
        ("ZF", "hook_2"),
    ]


def test_a_missed_swing_from_the_hook_that_holds_fails_instead_of_overshooting(model, tmp_path):
    """After the switch to the hook on bar 2, both ZB tries miss: the brachiation fails at
    B's check, on bar 2; it never flies ZF from bar 2 towards bar 3."""
    world = ScriptedWorld(model, ONE, tmp_path, catches=[LET_GO, False, False])
    assert world.run() == Status.FAILURE
    assert world.bb.get(keys.BAR) == 2
    assert [s.behavior for s in world.bb.get(keys.SWINGS)] == ["BF", "ZB", "ZB"]


@pytest.mark.parametrize(
    ("start", "first"),
    [("fixed_point: B, support_bar: 1", "BF"), ("fixed_point: F, support_bar: 0", "BF")],
)
def test_forward_then_backward_composes_from_b_or_f(model, tmp_path, start, first):
    """F on bar 0 is B on bar 1 from the other hook: either start brachiates forward at
    once, and the backward brachiation after it starts from the B it finds."""
    text = (
        "include: [lib/brachiation.yaml]\nladder: {n_bars: 4, spacing_m: 0.34}\n"
        f"start: {{{start}}}\nroot:\n  sequence:\n    memory: true\n    children:\n"
        "      - forward_brachiation: {controller: feedforward}\n"
        "      - backward_brachiation: {controller: feedforward}\n"
    )
    world = ScriptedWorld(model, text, tmp_path, catches=[True, True])
    assert world.run() == Status.SUCCESS
    assert [s.behavior for s in world.bb.get(keys.SWINGS)] == [first, "FB"]
    assert world.bb.get(keys.RECOVERIES) == 0
    # the hooks held bars {0, 1}, then {1, 2}, then {0, 1} again: F on bar 0
    assert world.bb.get(keys.BAR) == 0


def test_there_and_back_ends_on_bar_3_with_eight_brachiations(model, tmp_path):
    text = resource_path("trees", "there_and_back.yaml").read_text(encoding="utf-8")
    text = text.replace("controller: tvlqr,", "controller: feedforward,")
    world = ScriptedWorld(model, text, tmp_path, catches=[True] * 8)
    assert world.run(max_s=80.0) == Status.SUCCESS
    assert world.bb.get(keys.BAR) == 3 and world.bb.get(keys.RECOVERIES) == 0
    swings = world.bb.get(keys.SWINGS)
    assert [s.behavior for s in swings] == ["BF"] * 3 + ["FB"] * 3 + ["BF"] * 2
    # the arms alternate as the support; at a turn the hook that has just landed flies first
    assert [s.support for s in swings] == ["hook_1", "hook_2", "hook_1"] * 2 + ["hook_1", "hook_2"]
    assert all(s.success for s in swings)
