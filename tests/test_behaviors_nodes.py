"""Each node against a hand-written blackboard: timing, torque signs, status, safe exit."""

from __future__ import annotations

import functools
import math

import numpy as np
import py_trees
import pytest
from py_trees.common import Access, Status
from runner_support import sensor_frame

from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.actions import Catch, Idle, Release, SwitchSupport
from acromonk_bt.behaviors.conditions import (
    AtFixedPoint,
    Settled,
    SwingHookHolds,
    hang_angle_rad,
)
from acromonk_bt.behaviors.decorators import MissionTimeout
from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.estimation import ImuPassThrough
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support, switch_support
from acromonk_bt.resources import resource_path

PERIOD_S = 1.0 / 300.0


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


@pytest.fixture
def world():
    """The runner's side of the blackboard, with a clock."""
    py_trees.blackboard.Blackboard.clear()
    bb = py_trees.blackboard.Client(name="test world")
    for key in keys.RUNNER_KEYS:
        bb.register_key(key=key, access=Access.WRITE)
    bb.set(keys.TIME_S, 0.0)
    bb.set(keys.X, np.zeros(4))
    bb.set(keys.SUPPORT, Support.HOOK_1)
    bb.set(keys.BAR, 1)
    bb.set(keys.SWINGS, [])
    bb.set(keys.CATCHES, [])
    bb.set(keys.ACTIVE_SWING, -1)
    bb.set(keys.RECOVERIES, 0)
    bb.set(keys.TORQUE_NM, 0.0)
    return bb


def tick(node: py_trees.behaviour.Behaviour, bb, dq2: float | None = None) -> Status:
    if dq2 is not None:
        x = bb.get(keys.X).copy()
        x[3] = dq2
        bb.set(keys.X, x)
    node.tick_once()
    bb.set(keys.TIME_S, bb.get(keys.TIME_S) + PERIOD_S)
    return node.status


def run_until_done(node, bb, max_ticks: int = 3000) -> tuple[Status, list[float], list[float]]:
    torques, times = [], []
    for _ in range(max_ticks):
        times.append(bb.get(keys.TIME_S))
        status = tick(node, bb)
        torques.append(bb.get(keys.TORQUE_NM))
        if status != Status.RUNNING:
            return status, torques, times
    raise AssertionError("node never finished")


def test_release_br_pushes_2_5_nm_for_at_least_0_05_s_then_succeeds_on_velocity(world):
    node = Release("BR", "BR")
    statuses = []
    for k in range(30):
        dq2 = 3.0 if k >= 3 else 0.0  # fast from the 4th tick: too early to count
        statuses.append(tick(node, world, dq2))
        if statuses[-1] == Status.RUNNING:
            assert world.get(keys.TORQUE_NM) == 2.5
        else:
            break
    assert statuses[-1] == Status.SUCCESS
    assert (len(statuses) - 1) * PERIOD_S >= 0.05 > (len(statuses) - 2) * PERIOD_S
    assert world.get(keys.TORQUE_NM) == 0.0  # terminate() leaves no torque behind


def test_release_fails_after_its_timeout(world):
    node = Release("BR", "BR", timeout_s=0.2)
    status, _torques, times = run_until_done(node, world)
    assert status == Status.FAILURE
    assert times[-1] == pytest.approx(0.2, abs=1.5 * PERIOD_S)
    assert world.get(keys.TORQUE_NM) == 0.0


def test_release_fr_kicks_negative_then_sustains_positive(world):
    node = Release("FR", "FR", velocity_threshold_rad_s=100.0, timeout_s=0.3)
    _status, torques, times = run_until_done(node, world)
    profile = node.profile
    kick = [u for u, t in zip(torques, times, strict=True) if t < profile.kick_s]
    sustain = [u for u, t in zip(torques[:-1], times[:-1], strict=True) if t >= profile.kick_s]
    assert profile.kick_torque_nm < 0.0 < profile.torque_nm <= abs(profile.kick_torque_nm)
    # the motor's limit (configs/*.yaml): the robot's own FR kicked at it (FB_pd_1x_)
    assert max(abs(profile.kick_torque_nm), profile.torque_nm) <= 3.5
    assert kick and all(u == profile.kick_torque_nm for u in kick)
    assert sustain and all(u == profile.torque_nm for u in sustain)


def test_release_fr_under_a_delay_kicks_until_kick_s_in_effect_one_tick_between(world):
    """Under an actuation delay the kick's torque still acts until kick_s; the tick within
    whose period it ends commands the kick's and the sustain's mean over the period."""
    node = Release("FR", "FR", velocity_threshold_rad_s=100.0, timeout_s=0.3)
    node.setup(actuation_delay_s=PERIOD_S, control_period_s=PERIOD_S)
    _status, torques, times = run_until_done(node, world)  # the elbow never moves
    profile = node.profile
    kicks = sum(u == profile.kick_torque_nm for u in torques)
    assert kicks > 0 and all(u == profile.kick_torque_nm for u in torques[:kicks])
    rest = torques[kicks:-1]
    assert profile.kick_torque_nm < rest[0] <= profile.torque_nm
    assert rest[1:] and all(u == profile.torque_nm for u in rest[1:])
    # acting one period after the reading, the kick's last full tick acts until kick_s
    assert times[kicks] + PERIOD_S == pytest.approx(profile.kick_s, abs=PERIOD_S)


def _fly_release_script(node, world, script) -> None:
    """Tick ``node`` on each (q2, dq2) and check the torque it commands after it."""
    for k, (q2, dq2, torque_nm) in enumerate(script):
        world.set(keys.X, np.array([0.63, q2, 0.0, dq2]))
        assert tick(node, world) == Status.RUNNING, k
        assert world.get(keys.TORQUE_NM) == pytest.approx(torque_nm, abs=1e-9), k


def test_release_fr_kick_ends_on_elbow_travel_and_the_release_on_the_turn_back(world):
    """FR: -3.5 N m until the elbow has opened 0.07 rad, then +3.5 N m (no actuation delay:
    the kick ends on the reading past the angle, as the undelayed missions were measured);
    SUCCESS only once the elbow has closed 0.1 rad past its start angle, moving (dq2 > 1
    rad/s)."""
    q2_start = 2.0
    world.set(keys.X, np.array([0.63, q2_start, 0.0, 0.0]))
    node = Release("FR", "FR")
    # (q2, dq2) seen on each tick, and the torque the node must command after it
    _fly_release_script(
        node,
        world,
        [
            (q2_start, 0.0, -3.5),
            (q2_start - 0.06, -2.0, -3.5),
            (q2_start - 0.068, -3.0, -3.5),  # 0.068 rad: not yet, whatever the rate
            (q2_start - 0.07, -3.0, 3.5),  # opened 0.07 rad: the kick ends
            (q2_start - 0.02, 5.0, 3.5),  # moving fast, but not yet past the start
            (q2_start + 0.09, 6.0, 3.5),  # 0.09 rad past the start: not yet
        ],
    )
    for _ in range(30):  # the last state held until past min_duration_s: still running
        assert tick(node, world) == Status.RUNNING
    world.set(keys.X, np.array([0.63, q2_start + 0.11, 0.0, 6.0]))
    assert tick(node, world) == Status.SUCCESS
    assert "released at q2 = 2.11" in node.feedback_message


def test_release_fr_kick_ends_a_period_early_under_one_period_of_actuation_delay(world):
    """The virtual robot's torque takes effect one period after its reading: the kick ends
    on the elbow angle predicted for then (the robot's kick otherwise ran one period long,
    0.02 rad at 7 rad/s, and threw both hooks off their bars: configs/README.md)."""
    q2_start = 2.0
    world.set(keys.X, np.array([0.63, q2_start, 0.0, 0.0]))
    node = Release("FR", "FR")
    node.setup(actuation_delay_s=PERIOD_S, control_period_s=PERIOD_S)
    _fly_release_script(
        node,
        world,
        [
            (q2_start, 0.0, -3.5),
            (q2_start - 0.05, -2.0, -3.5),  # 0.057 rad then, 0.063 a period later: kick
            # 0.055 now, 0.065 then, 3 rad/s: 0.07 rad half way through the period
            (q2_start - 0.055, -3.0, 0.0),
        ],
    )
    node = Release("FR", "FR")
    node.setup(actuation_delay_s=PERIOD_S, control_period_s=PERIOD_S)
    # 0.06 rad now, 0.07 when this tick's torque takes effect: no more kick
    _fly_release_script(node, world, [(q2_start, 0.0, -3.5), (q2_start - 0.06, -3.0, 3.5)])


def test_release_fr_kicks_farther_hanging_from_hook_2_under_a_delay(world):
    """Under the delay's mean last tick, with hook_2 supporting (the heavy motor arm in
    front), the kick ends at 0.08 rad (0.07 freed hook_2's front hook in 4 of 20 starts;
    docs/trees.md, "FR"); with no delay at 0.07 as on main; a travel the tree asks for holds
    on either support."""
    profile = Release("FR", "FR").profile
    for delayed in (False, True):
        assert profile.kick_travel_for(Support.HOOK_1, delayed) == 0.07
    assert profile.kick_travel_for(Support.HOOK_2, False) == 0.07
    assert profile.kick_travel_for(Support.HOOK_2, True) == 0.08
    asked = Release("FR", "FR", kick_travel_rad=0.05).profile
    for support in Support:
        assert asked.kick_travel_for(support, True) == 0.05


def test_release_fr_kick_lasts_at_most_kick_s(world):
    node = Release("FR", "FR", timeout_s=1.0)
    _status, torques, times = run_until_done(node, world)  # the elbow never moves
    kick = [t for u, t in zip(torques, times, strict=True) if u == node.profile.kick_torque_nm]
    assert kick[-1] == pytest.approx(node.profile.kick_s, abs=1.5 * PERIOD_S)
    assert _status == Status.FAILURE  # never turned back: the hook is still on the bar


def _catch(model, world, kind: str, groove_off_yz=(0.0, 0.0), **params) -> Catch:
    """A catch set up on the 0.34 m ladder, hook_1 supporting on bar 1, the swing hook's
    groove ``groove_off_yz`` from the bar the catch seats it on (FC: bar 2, BC: bar 0)."""
    node = Catch(kind, kind, **params)
    node.setup(model=model, ladder=Ladder.uniform(4, 0.34))
    _place_swing_hook(model, world, node.bar_step, groove_off_yz)
    return node


def _place_swing_hook(model, world, bar_step: int, groove_off_yz) -> None:
    bar_yz = np.array([0.34 * bar_step, 0.0])
    q = model.pinned(Support.HOOK_1).inverse_kinematics(bar_yz + np.asarray(groove_off_yz))
    world.set(keys.X, np.concatenate([q, [0.0, 0.0]]))


@pytest.mark.parametrize(("kind", "sign"), [("FC", -1.0), ("BC", 1.0)])
def test_catch_idles_0_1_s_then_pushes_0_8_nm_for_0_1_s(world, model, kind, sign):
    """The paper's catch; a hook seated during the push ends it there, with no seat push."""
    status, torques, times = run_until_done(_catch(model, world, kind), world)
    assert status == Status.SUCCESS
    pushing = [t for u, t in zip(torques, times, strict=True) if u != 0.0]
    assert all(u in (0.0, sign * 0.8) for u in torques)
    assert pushing[0] == pytest.approx(0.1, abs=1.5 * PERIOD_S)
    assert pushing[-1] - pushing[0] == pytest.approx(0.1, abs=1.5 * PERIOD_S)
    assert times[-1] == pytest.approx(0.2, abs=1.5 * PERIOD_S)
    (record,) = world.get(keys.CATCHES)
    assert record.seated and record.pushes == [] and record.kind == kind
    assert record.seat_start_s == pytest.approx(0.2, abs=1.5 * PERIOD_S)


@pytest.mark.parametrize(("kind", "sign"), [("FC", -1.0), ("BC", 1.0)])
def test_a_catch_whose_hook_stays_out_of_its_groove_pushes_then_fails_saying_where(
    world, model, kind, sign
):
    """paper_ladder's last landing on the virtual robot: the groove 17 mm above the bar's
    centre, 3 mm behind (the delayed scene's ground truth), the hook on top of the bar. The
    seat phase watches settle_s at zero torque, pushes seat_torque_nm for seat_push_s in the
    catch's direction, seat_pushes times, then fails and says how far the hook is."""
    node = _catch(model, world, kind, (-0.003, 0.017))
    status, torques, times = run_until_done(node, world)
    assert status == Status.FAILURE
    seat_u = sign * node.seat_torque_nm  # above its seat: apart, the catch's own direction
    assert all(u in (0.0, sign * 0.8, seat_u) for u in torques)
    pushes = [t for u, t in zip(torques, times, strict=True) if u == seat_u]
    assert len(pushes) == pytest.approx(node.seat_pushes * node.seat_push_s / PERIOD_S, abs=3)
    # the paper's catch, then (settle, push) per push, then the last settle
    expected_s = 0.2 + node.seat_pushes * (node.settle_s + node.seat_push_s) + node.settle_s
    assert times[-1] == pytest.approx(expected_s, abs=(3 + 2 * node.seat_pushes) * PERIOD_S)
    assert f"after {node.seat_pushes} seat pushes" in node.feedback_message
    assert "0.017 m from its seat on bar" in node.feedback_message
    assert "hook_1 on bar 1" in node.feedback_message  # where the robot is (_where)
    (record,) = world.get(keys.CATCHES)
    assert not record.seated and len(record.pushes) == node.seat_pushes
    assert world.get(keys.TORQUE_NM) == 0.0


def test_a_catch_that_missed_its_bar_fails_after_the_watch_without_pushing(world, model):
    """A hook 0.2 m from its bar (a missed landing) is not on its bar: no seat push (on the
    robot it would only swing the arm), FAILURE once the watch is over, saying so."""
    node = _catch(model, world, "FC", (0.0, -0.2))
    status, torques, times = run_until_done(node, world)
    assert status == Status.FAILURE
    assert all(u in (0.0, -0.8) for u in torques)  # the paper's push only
    assert times[-1] == pytest.approx(0.2 + node.settle_s, abs=2 * PERIOD_S)
    assert "the hook missed its bar: hook_2 0.200 m from its seat on bar 2" in (
        node.feedback_message
    )
    (record,) = world.get(keys.CATCHES)
    assert not record.seated and record.pushes == []


def test_a_seat_push_ends_as_soon_as_the_hook_is_in(world, model):
    """Held on, a push that has seated the hook can lift the other one off its bar
    (paper_ladder, the delayed scene: 1.5 N m for 0.3 s): it ends on the tick the estimate
    shows the hook in its groove, and the catch then judges it at zero torque."""
    node = _catch(model, world, "FC", (-0.003, 0.017))
    pushed = 0
    for _ in range(600):
        status = tick(node, world)
        if world.get(keys.TORQUE_NM) == -node.seat_torque_nm:
            pushed += 1
            if pushed == 3:  # the third tick of the push drops it in
                _place_swing_hook(model, world, node.bar_step, (0.0, 0.0))
        if status != Status.RUNNING:
            break
    assert status == Status.SUCCESS, node.feedback_message
    (record,) = world.get(keys.CATCHES)
    assert record.seated and len(record.pushes) == 1
    (push,) = record.pushes
    assert push[1] - push[0] == pytest.approx(3 * PERIOD_S, abs=1.5 * PERIOD_S)
    assert "after 1 seat pushes" in node.feedback_message


@pytest.mark.parametrize(
    ("kind", "beyond_m", "above_m", "apart"),
    [
        ("FC", -0.005, 0.0, True),
        ("FC", 0.005, 0.0, False),
        ("BC", -0.005, 0.0, True),
        ("BC", 0.005, 0.0, False),
        ("FC", 0.004, 0.004, False),  # paper_ladder pd seed 9: hook_1 4.4 mm behind, 3.1 below
        ("FC", 0.003, 0.017, True),  # on top of the bar ahead, a little beyond: apart
    ],
)
def test_a_seat_push_moves_the_hooks_apart_or_together_as_the_offset_says(
    world, model, kind, beyond_m, above_m, apart
):
    """The hook short of its seat (towards the support) or on top of its bar: the hooks
    apart, the catch's own direction (FC's closing the elbow moves the front hook forward
    and the support hook back, measured in the scene); beyond it (the hooks farther apart
    than their bars, as when the support hook slid out behind its groove after a landing,
    which also reads a few mm above): together."""
    step = {"FC": 1, "BC": -1}[kind]
    node = _catch(model, world, kind, (beyond_m * step, above_m))
    _status, torques, _times = run_until_done(node, world)
    catch_nm = {"FC": -1.0, "BC": 1.0}[kind] * node.seat_torque_nm
    seat = {u for u in torques if abs(u) == node.seat_torque_nm}
    assert seat == {catch_nm if apart else -catch_nm}


def test_a_catch_on_the_bar_behind_judges_the_back_hook(world, model):
    """bar: behind (FC's direction re-seating the back hook, forward_brachiation_flow): the
    seat test is on the bar behind; the bar ahead is far from that hook."""
    node = _catch(model, world, "FC", bar="behind", idle_s=0.0, duration_s=0.1)
    assert node.bar_step == -1
    status, _torques, _times = run_until_done(node, world)
    assert status == Status.SUCCESS, node.feedback_message
    world.set(keys.CATCHES, [])
    node = _catch(model, world, "FC")
    _place_swing_hook(model, world, -1, (0.0, 0.0))  # the hook on the bar behind instead
    assert run_until_done(node, world)[0] == Status.FAILURE


def test_preempted_node_leaves_zero_torque(world):
    node = Release("BR", "BR")
    tick(node, world)
    assert world.get(keys.TORQUE_NM) == 2.5
    node.stop(Status.INVALID)
    assert world.get(keys.TORQUE_NM) == 0.0


def test_idle_lasts_its_duration_with_zero_torque(world):
    status, torques, times = run_until_done(Idle("pause", 0.25), world)
    assert status == Status.SUCCESS and set(torques) == {0.0}
    assert times[-1] == pytest.approx(0.25, abs=1.5 * PERIOD_S)


def test_switch_support_re_expresses_the_state_and_moves_the_bar(world):
    ladder = Ladder.uniform(4)
    x = np.array([0.6, 1.9, -0.4, 0.2])
    world.set(keys.X, x)
    world.set(keys.SWINGS, [keys.SwingRecord("BF", "pd", "hook_1", False, 0.0, completed=True)])
    node = SwitchSupport("switch", "F")
    node.setup(ladder=ladder)
    assert tick(node, world) == Status.SUCCESS
    expected, support = switch_support(x, Support.HOOK_1)
    assert np.allclose(world.get(keys.X), expected) and world.get(keys.SUPPORT) is support
    assert world.get(keys.BAR) == 2
    assert world.get(keys.SWINGS)[-1].success
    world.set(keys.BAR, 3)
    assert tick(node, world) == Status.FAILURE  # no bar 4 on a four-bar ladder
    assert world.get(keys.BAR) == 3


@pytest.mark.parametrize("support", list(Support))
def test_at_fixed_point_uses_the_hook_position_of_the_estimated_state(world, model, support):
    ladder = Ladder((0.0, 0.30, 0.72))  # irregular: 0.30 m behind, 0.42 m ahead of bar 1
    nodes = {p: AtFixedPoint(f"at {p}?", p) for p in "ZBF"}
    for node in nodes.values():
        node.setup(model=model, ladder=ladder)
    world.set(keys.SUPPORT, support)
    pinned = model.pinned(support)
    cases = {
        "F": pinned.inverse_kinematics(np.array([0.42, 0.01])),
        "B": pinned.inverse_kinematics(np.array([-0.30, -0.01])),
        "Z": np.zeros(2),
    }
    for point, q in cases.items():
        world.set(keys.X, np.concatenate([q, [0.5, -0.5]]))
        results = {p: tick(n, world) for p, n in nodes.items()}
        assert results == {p: Status.SUCCESS if p == point else Status.FAILURE for p in "ZBF"}
    world.set(keys.X, np.full(4, math.nan))
    assert tick(nodes["Z"], world) == Status.FAILURE


def _estimate_hanging_from(model, real: Support, believed: Support, x_real, ekf: bool):
    """What the estimator says when the robot really hangs from ``real`` at ``x_real`` (its
    pinned state) and the tree believes ``believed`` holds: 1 s of frames at rest."""
    estimator = ImuEncoderEkf(RobotModel(damping=True)) if ekf else ImuPassThrough(model)
    estimator.reset(sensor_frame(model, real, x_real, 0.0), believed)
    for k in range(1, 301):
        x = estimator.update(sensor_frame(model, real, x_real, k * PERIOD_S), believed, 0.0)
    return x


@pytest.mark.parametrize("ekf", [False, True])
@pytest.mark.parametrize("believed", list(Support))
def test_swing_hook_holds_from_the_estimate_when_the_other_hook_holds(world, model, believed, ekf):
    """The sensors see the arms' absolute angles, not the pivot: hanging at rest from the
    other hook (the elbow 0.1 rad bent, the centre of mass below that hook), the estimate
    pinned at the believed support still lets the node tell which hook holds; hanging from
    the believed support it says the support holds; in F (both hooks on bars) too."""
    ladder = Ladder.uniform(4)
    nodes = {bar: SwingHookHolds(f"holds {bar}?", bar) for bar in ("ahead", "behind")}
    for node in nodes.values():
        node.setup(model=model, ladder=ladder)
    world.set(keys.SUPPORT, believed)
    for real in Support:
        pinned = model.pinned(real)
        q2 = 0.1
        # the shoulder angle at which the centre of mass hangs below the holding hook
        q1 = -hang_angle_rad(np.zeros(2), pinned.com_position(np.array([0.0, q2])))
        x = _estimate_hanging_from(model, real, believed, np.array([q1, q2, 0.0, 0.0]), ekf)
        world.set(keys.X, x)
        expected = Status.SUCCESS if real is not believed else Status.FAILURE
        results = {b: tick(n, world) for b, n in nodes.items()}
        assert results == dict.fromkeys(nodes, expected), nodes["ahead"].feedback_message
    q_f = model.pinned(believed).inverse_kinematics(np.array([0.34, 0.0]))
    world.set(keys.X, np.concatenate([q_f, [0.0, 0.0]]))
    assert tick(nodes["ahead"], world) == Status.FAILURE
    assert "both hooks on bars" in nodes["ahead"].feedback_message


def test_at_z_refuses_a_robot_that_hangs_from_the_other_hook_or_lies_off_the_ladder(world, model):
    """Hanging straight from hook_2 while the tree believes hook_1: the estimate has the
    arms pointing up from hook_1's bar; lying on the floor: horizontal. Neither is a Z to
    swing up from."""
    node = AtFixedPoint("at Z?", "Z")
    node.setup(model=model, ladder=Ladder.uniform(4))
    world.set(keys.X, switch_support(np.zeros(4), Support.HOOK_2)[0])
    assert tick(node, world) == Status.FAILURE
    assert "another hook holds" in node.feedback_message
    world.set(keys.X, np.zeros(4))
    assert tick(node, world) == Status.SUCCESS
    # lying on the floor off the ladder (measured after an FR threw both hooks off)
    world.set(keys.X, np.array([1.56, 0.1, 0.0, 0.0]))
    assert tick(node, world) == Status.FAILURE


def test_at_fixed_point_f_fails_when_the_hook_is_beyond_the_tolerance(world, model):
    node = AtFixedPoint("at F?", "F", tolerance_m=0.04)
    node.setup(model=model, ladder=Ladder.uniform(3))
    pinned = model.pinned(Support.HOOK_1)
    world.set(keys.X, np.concatenate([pinned.inverse_kinematics(np.array([0.34, 0.035])), [0, 0]]))
    assert tick(node, world) == Status.SUCCESS
    world.set(keys.X, np.concatenate([pinned.inverse_kinematics(np.array([0.34, 0.05])), [0, 0]]))
    assert tick(node, world) == Status.FAILURE


@functools.cache
def _shipped_end_check() -> tuple[float, float, float]:
    """(tolerance_m, hold_s, within_s) of the shipped missions' end check
    (trees/lib/brachiation.yaml, end_seated), as single_bf.yaml builds it."""
    root = load_mission(resource_path("trees", "single_bf.yaml")).build()
    (node,) = [n for n in root.iterate() if n.name == "both hooks seated?"]
    return node.tolerance_m, node.hold_s, node.within_s


def _seated_verdict(world, model, groove_off_yz, noise_rad: float = 0.0, seed: int = 0):
    """The end check on a robot in B one bar on (hook_1 seated on bar 5, the tree believing
    hook_2, its last landing, supports on bar 6) whose hook_2 groove lies ``groove_off_yz``
    from bar 6's centre: the pass-through estimate of its sensor frames (encoder noise
    ``noise_rad``) ticked each period, as the runner does, until the node decides."""
    rng = np.random.default_rng(seed)
    tolerance_m, hold_s, within_s = _shipped_end_check()
    node = AtFixedPoint(
        "both hooks seated?", "B", tolerance_m=tolerance_m, hold_s=hold_s, within_s=within_s
    )
    node.setup(model=model, ladder=Ladder.uniform(7))
    q = model.pinned(Support.HOOK_1).inverse_kinematics(np.array([0.34, 0.0]) + groove_off_yz)
    x_real = np.concatenate([q, [0.0, 0.0]])
    estimator = ImuPassThrough(model)
    world.set(keys.SUPPORT, Support.HOOK_2)
    world.set(keys.BAR, 6)
    statuses = []
    for k in range(int(1.0 / PERIOD_S)):
        frame = sensor_frame(model, Support.HOOK_1, x_real, k * PERIOD_S)
        frame = frame._replace(elbow_pos_rad=frame.elbow_pos_rad + rng.normal(0.0, noise_rad))
        if k == 0:
            estimator.reset(frame, Support.HOOK_2)
        world.set(keys.X, estimator.update(frame, Support.HOOK_2, 0.0))
        statuses.append(tick(node, world))
        if statuses[-1] != Status.RUNNING:
            break
    return statuses, node.feedback_message


def test_the_end_check_fails_a_last_hook_that_rests_on_its_bar_outside_its_groove(world, model):
    """The defect the final check had: /mission/bar said 6 while hook_2 lay on bar 6
    outside its groove. From the estimate (pinned at hook_2's groove on the bar's centre)
    that shows as hook_1 off bar 5 by the groove's offset: measured 18 mm (irregular_ladder's
    last hook, 10 mm behind and 15 mm above its bar) and 9-12 mm (forward_5x_flow under
    FC's re-seat push); seated, 0-1 mm (EKF, at rest). The check waits within_s for the hook
    to drop in, then fails, and says how far it is."""
    _, hold_s, within_s = _shipped_end_check()
    statuses, message = _seated_verdict(world, model, np.array([-0.010, 0.015]))
    assert statuses[-1] == Status.FAILURE, message
    assert len(statuses) * PERIOD_S >= within_s  # it waited for the hook to drop in
    assert "0.018 m from bar 5" in message
    statuses, message = _seated_verdict(world, model, np.array([0.0, 0.0]))
    assert statuses[-1] == Status.SUCCESS, message
    # RUNNING until a full window is in: one tick cannot decide
    assert len(statuses) * PERIOD_S >= hold_s


@pytest.mark.parametrize("seed", range(5))
def test_the_end_check_averages_the_offset_not_its_norm_under_sensor_noise(world, model, seed):
    """Encoder noise of 0.045 rad (the bench's sensor_noise scenario puts 0.025 rad on the
    encoder and on the IMU's attitude; here more, on the encoder alone) turns link 1 about
    the elbow and moves the estimated hook ~13 mm a tick, so the mean of that distance
    stays above the 7 mm tolerance however long the window (measured: a node averaging
    distances fails all five seeds here, 1 of 5 at 0.035 rad); the window's mean offset
    (30 ticks) still tells a seated robot from one 12 mm out of its groove."""
    noise_rad = 0.045
    statuses, message = _seated_verdict(world, model, np.zeros(2), noise_rad, seed)
    assert statuses[-1] == Status.SUCCESS, message
    statuses, message = _seated_verdict(world, model, np.array([0.0, 0.012]), noise_rad, seed)
    assert statuses[-1] == Status.FAILURE, message


def test_settled_compares_both_joint_rates(world):
    node = Settled("settled?", 0.2)
    for dq, expected in (
        ([0.1, -0.19], Status.SUCCESS),
        ([0.25, 0.0], Status.FAILURE),
        ([0.0, -0.3], Status.FAILURE),
    ):
        world.set(keys.X, np.array([0.0, 0.0, *dq]))
        assert tick(node, world) == expected


def test_timeout_runs_on_mission_time_not_wall_time(world):
    child = py_trees.decorators.FailureIsRunning("wait", Settled("settled?", 0.2))
    node = MissionTimeout("timeout", child, duration_s=0.5)
    world.set(keys.X, np.array([0.0, 0.0, 1.0, 0.0]))
    status, _, times = run_until_done(node, world)
    assert status == Status.FAILURE
    assert times[-1] == pytest.approx(0.5, abs=1.5 * PERIOD_S)


def test_settled_with_a_hold_ignores_the_turning_point_of_a_swing(world):
    """A pendulum's rates pass zero at each turning point; rest means staying calm."""
    node = py_trees.decorators.FailureIsRunning("wait", Settled("settled?", 0.2, hold_s=0.3))
    t = 0.0
    for _ in range(int(1.0 / PERIOD_S)):  # swinging at 1 Hz, 1 rad/s amplitude
        world.set(keys.X, np.array([0.0, 0.0, math.cos(2 * math.pi * t), 0.0]))
        assert tick(node, world) == Status.RUNNING
        t += PERIOD_S
    world.set(keys.X, np.zeros(4))
    status, _, times = run_until_done(node, world)
    assert status == Status.SUCCESS
    assert times[-1] - 1.0 == pytest.approx(0.3, abs=2 * PERIOD_S)


def test_a_touch_before_the_plan_s_end_holds_the_plan_s_elbow_not_its_final_angle(
    world, model, monkeypatch
):
    """The BF plans' elbow turns back in their last 0.13 s (hook_1: q2 2.13 -> 2.015 rad).
    Under the actuation delay the hook touches the bar there; a hold that stepped to the
    final angle met 0.1 rad of error and pushed at the 3 N m limit (a landing that pulled
    the old support hook out of its groove). On the plan, the hold's torque is the plan's
    own input (PD error zero), far inside the limit, and the swing holds on."""
    from acromonk_bt.behaviors.actions import Swing

    swing = Swing("BF", "BF", hold_s=0.4)
    swing.setup(model=model, ladder=Ladder.uniform(7, 0.34))
    monkeypatch.setattr(swing, "_touching", lambda x: True)
    plan = swing._plans[(None, Support.HOOK_1)]
    world.set(keys.X, plan.state(0.0))
    assert tick(swing, world) == Status.RUNNING
    t_touch_s = plan.duration_s - 0.13
    assert plan.state(t_touch_s)[1] - plan.xf[1] > 0.05  # the elbow still has to open
    world.set(keys.TIME_S, t_touch_s)
    world.set(keys.X, plan.state(t_touch_s))
    assert tick(swing, world) == Status.RUNNING
    u_nm = world.get(keys.TORQUE_NM)
    assert u_nm == pytest.approx(plan.input(t_touch_s), abs=0.05)  # schedule interpolation
    assert abs(u_nm) < 1.0


def test_a_touch_with_the_elbow_short_of_the_final_angle_holds_on(world, model, monkeypatch):
    """A hook that came down slowly can rest on top of the bar ahead with the elbow 0.02 rad
    short of the plan's final angle (irregular_ladder, pd seed 1: 1.582 against 1.563 rad,
    the groove 13.6 mm above the bar), where the catch's 0.8 N m does not slide it in. Its
    tolerance (0.01 rad) keeps the hold pushing there; within it the swing ends."""
    from acromonk_bt.behaviors.actions import Swing

    swing = Swing("BF", "BF", hold_s=0.4, hold_tolerance_rad=0.01)
    swing.setup(model=model, ladder=Ladder.uniform(7, 0.34))
    monkeypatch.setattr(swing, "_touching", lambda x: True)
    plan = swing._plans[(None, Support.HOOK_1)]
    world.set(keys.X, plan.state(0.0))
    assert tick(swing, world) == Status.RUNNING
    world.set(keys.TIME_S, plan.duration_s)
    short = plan.xf.copy()
    short[1] += 0.019 * np.sign(plan.state(plan.duration_s - 0.13)[1] - plan.xf[1])
    world.set(keys.X, short)
    assert tick(swing, world) == Status.RUNNING
    world.set(keys.X, plan.xf + np.array([0.0, 0.009, 0.0, 0.0]))
    assert tick(swing, world) == Status.SUCCESS


def test_the_swing_skips_the_shell_only_where_it_cannot_touch_the_bar():
    """Swing._touching skips the shell's points while groove-to-bar distance minus the
    shell's reach exceeds the touch distance: that is a lower bound of the shell's gap
    (triangle inequality), so the swing ends exactly where it did when every tick looked at
    every point. Checked over random poses of either support near a bar ahead."""
    from acromonk_bt.behaviors.actions import Swing
    from acromonk_bt.hook_shell import shell_gap_m

    robot, ladder = RobotModel(), Ladder.uniform(7, 0.34)
    swing = Swing("BF", "BF")
    swing.setup(model=robot, ladder=ladder)
    bar_yz = np.array([0.34, 0.0])
    rng = np.random.default_rng(3)
    for support in Support:
        pinned = robot.pinned(support)
        for _ in range(300):
            q = rng.uniform(-np.pi, np.pi, 2)
            groove = pinned.frame_position(pinned.swing_hook, q)
            bound = np.hypot(*(groove - bar_yz)) - swing._shell_reach_m - ladder.radius_m
            gap = shell_gap_m(pinned, q, swing._shell_rest_yz, bar_yz, ladder.radius_m)
            assert bound <= gap + 1e-12


def test_the_swing_s_shell_is_the_hooks_it_is_given():
    """The swing node's touch check uses the shell of the hooks the Runner gives it (the
    scene's): the hand-made chain's by default, the mesh hooks' in the mesh scene (the
    planner's shell function, ``hook_shell.shell_rest_yz``, either way)."""
    from acromonk_bt.behaviors.actions import Swing
    from acromonk_bt.hook_shell import shell_rest_yz
    from acromonk_bt.hooks import HookGeometry, load_mesh_hooks

    robot, ladder = RobotModel(), Ladder.uniform(7, 0.34)
    for hook in (None, HookGeometry(), load_mesh_hooks()):
        swing = Swing("BF", "BF")
        swing.setup(model=robot, ladder=ladder, hook=hook)
        want = shell_rest_yz(robot, ladder.radius_m, hook if hook is not None else HookGeometry())
        np.testing.assert_array_equal(swing._shell_rest_yz, want)
    default = shell_rest_yz(robot, ladder.radius_m)
    mesh = shell_rest_yz(robot, ladder.radius_m, load_mesh_hooks())
    # the hand-made chain's 37 points, the mesh outline's 58 (every 5 mm); the mesh hook
    # curls back behind the groove: it reaches farther (measured 69.7 mm against 63.2)
    assert (len(default), len(mesh)) == (37, 58)
    assert np.max(np.hypot(*mesh.T)) > np.max(np.hypot(*default.T)) + 0.005
