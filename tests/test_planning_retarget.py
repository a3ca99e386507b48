"""--ladder-spacing: boundary states at a bar move with it (hook-point IK, as in the paper)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from acromonk_bt.errors import UsageError
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.collocation import SwingProblem
from acromonk_bt.planning.config import BEHAVIORS, default_config_path, load_config
from acromonk_bt.planning.retarget import (
    GAP_ARRIVAL,
    arc_approach_state,
    for_gaps,
    for_ladder_spacing,
    gap_arrival_elbow_offset_rad,
)


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel()


@pytest.mark.parametrize("support", list(Support))
@pytest.mark.parametrize("behavior", BEHAVIORS)
def test_same_spacing_keeps_the_states(behavior: str, support: Support, robot):
    config = load_config(default_config_path(behavior))
    moved = for_ladder_spacing(config, config.ladder_spacing_m, robot.pinned(support))
    np.testing.assert_allclose(moved.x0, config.x0, atol=1e-9)
    np.testing.assert_allclose(moved.xf, config.xf, atol=1e-9)


@pytest.mark.parametrize("support", list(Support))
@pytest.mark.parametrize("behavior", BEHAVIORS)
def test_hook_follows_its_bar(behavior: str, support: Support, robot):
    pinned = robot.pinned(support)
    config = load_config(default_config_path(behavior))
    moved = for_ladder_spacing(config, 0.38, pinned)
    assert moved.ladder_spacing_m == 0.38
    hook = pinned.swing_hook
    for key, letter in (("x0", behavior[0]), ("xf", behavior[1])):
        old, new = np.asarray(getattr(config, key)), np.asarray(getattr(moved, key))
        if letter == "Z":
            np.testing.assert_array_equal(new, old)
            continue
        shift = np.array([0.04 if letter == "F" else -0.04, 0.0])
        np.testing.assert_allclose(
            pinned.frame_position(hook, new[:2]), pinned.frame_position(hook, old[:2]) + shift,
            atol=1e-9,
        )  # fmt: skip
        np.testing.assert_allclose(
            pinned.frame_velocity(hook, new[:2], new[2:]),
            pinned.frame_velocity(hook, old[:2], old[2:]),
            atol=1e-9,
        )


def test_unreachable_spacing_names_the_option(robot):
    config = load_config(default_config_path("BF"))
    with pytest.raises(UsageError, match=r"--ladder-spacing 0\.9: .*spans at most"):
        for_ladder_spacing(config, 0.9, robot.pinned(Support.HOOK_1))
    with pytest.raises(UsageError, match=r"--ladder-spacing -0\.1"):
        for_ladder_spacing(config, -0.1, robot.pinned(Support.HOOK_1))


def test_shipped_bf_ends_on_the_arc_through_the_bar_ahead():
    """BF's xf is the IK state of trajectories/BF.yaml's comment: holding its elbow angle, the
    support arm's swing brings the groove to 4 mm behind the bar centre (the +0.015 rad),
    from 22 mm above it (0.06 rad: the arrival the motor lifts, issue 16's energy)."""
    pinned = RobotModel().pinned(Support.HOOK_1)
    config = load_config(default_config_path("BF"))
    expected = arc_approach_state(pinned, np.array([0.34, 0.0]), 0.015, 0.06, -1.0)
    np.testing.assert_allclose(config.xf, expected, atol=1e-12)
    q1 = np.linspace(config.xf[0] - 0.2, config.xf[0], 401)
    hook = [pinned.frame_position(pinned.swing_hook, np.array([a, config.xf[1]])) for a in q1]
    assert min(np.linalg.norm(np.asarray(hook) - [0.34, 0.0], axis=1)) < 0.0045
    assert pinned.frame_position(pinned.swing_hook, np.asarray(config.xf[:2]))[1] > 0.02


@pytest.mark.parametrize("support", list(Support))
def test_for_gaps_moves_the_arc_approach_to_the_bar_ahead_and_starts_at_the_release(
    support: Support, robot
):
    """xf keeps the per-gap plans' offsets from the IK pose on the bar ahead (GAP_ARRIVAL:
    +0.08 rad shoulder, +0.015 rad elbow, the groove above the bar on the support arm's
    arc) and its rates, and the authors' cost: the 0.34 m BF's lower arrival and its
    weight on the elbow's work were measured on that ladder only."""
    pinned = robot.pinned(support)
    config = load_config(default_config_path("BF")).for_support(support)
    release = np.array([-0.37, -2.28, -0.27, 1.6])  # ~ the scene's release at 0.25 m behind
    gapped = for_gaps(config, 0.25, 0.45, pinned, release)
    assert (gapped.spacing_behind_m, gapped.ladder_spacing_m) == (0.25, 0.45)
    np.testing.assert_allclose(gapped.x0, release)
    on_bar = pinned.inverse_kinematics(np.array([0.45, 0.0]))
    elbow, shoulder, rate = GAP_ARRIVAL
    np.testing.assert_allclose(np.asarray(gapped.xf[:2]) - on_bar, [shoulder, elbow], atol=1e-6)
    np.testing.assert_allclose(gapped.xf[2:], [rate, 0.0])
    assert gapped.energy_weight == 0.0
    groove = pinned.frame_position(pinned.swing_hook, np.asarray(gapped.xf[:2]))
    assert np.linalg.norm(groove - [0.45, 0.0]) <= 0.05 and groove[1] > 0.015
    # the groove starts closer to the bar behind's centre than 10 mm: the clearance follows
    start = pinned.frame_position(pinned.swing_hook, release[:2])
    assert gapped.bar_clearance_m == pytest.approx(
        min(0.01, np.linalg.norm(start - [-0.25, 0.0]) - 3e-3)
    )
    # the 0.34 m plan's duration bounds and guess are not carried to other gaps
    assert gapped.time_step_bounds_s() == (config.min_time_step_s, config.max_time_step_s)
    assert gapped.initial_guess_plan_by_support is None and not gapped.warm_start_from_plan


def test_the_elbow_offset_of_a_per_gap_arrival_falls_towards_the_arms_reach(robot):
    """Up to 0.45 m ahead the per-gap BFs keep GAP_ARRIVAL's +0.015 rad elbow (their plans
    as they were); beyond, the offset falls to -0.02 rad at 0.58 m, inside the elbow angles
    at which the scene seats the hook there (-0.04..0.00 rad; +0.015 left it on top of the
    bar, retarget.GAP_ARRIVAL_ELBOW_BY_AHEAD), and stays there up to the arm's reach."""
    elbow = GAP_ARRIVAL[0]
    for ahead_m in (0.22, 0.30, 0.34, 0.45):
        assert gap_arrival_elbow_offset_rad(ahead_m) == elbow
    offsets = [gap_arrival_elbow_offset_rad(a) for a in np.linspace(0.45, 0.62, 18)]
    assert all(b <= a for a, b in itertools.pairwise(offsets))
    assert gap_arrival_elbow_offset_rad(0.58) == pytest.approx(-0.02)
    assert gap_arrival_elbow_offset_rad(robot.reach_m) == pytest.approx(-0.02)
    support = Support.HOOK_1
    pinned = robot.pinned(support)
    config = load_config(default_config_path("BF")).for_support(support)
    release = np.array([-0.4533, -2.1035, -0.2045, 1.9667])  # the scene's, 0.30 m behind
    gapped = for_gaps(config, 0.30, 0.58, pinned, release)
    on_bar = pinned.inverse_kinematics(np.array([0.58, 0.0]))
    np.testing.assert_allclose(
        np.asarray(gapped.xf[:2]) - on_bar, [GAP_ARRIVAL[1], -0.02], atol=1e-6
    )


@pytest.mark.parametrize("support", list(Support))
def test_a_per_gap_zf_aims_its_elbow_as_the_bf_onto_the_same_bar(support: Support, robot):
    """ZF keeps its config's arc approach (shoulder +0.08 rad, rates) moved to the bar ahead,
    its elbow offset shifted as GAP_ARRIVAL_ELBOW_BY_AHEAD shifts BF's: unchanged up to 0.45
    m ahead, and at 0.58 m the same -0.02 rad as the BF there (ZF.yaml's +0.015, as the
    nearer bars', left the recovery's hook on top of bar 4, 18 mm above it)."""
    pinned = robot.pinned(support)
    config = load_config(default_config_path("ZF")).for_support(support)
    own = np.asarray(config.xf[:2]) - pinned.inverse_kinematics(np.array([0.34, 0.0]))
    assert own[1] == pytest.approx(GAP_ARRIVAL[0], abs=1e-9)  # ZF.yaml's comment
    bf = load_config(default_config_path("BF")).for_support(support)
    release = np.array([-0.4533, -2.1035, -0.2045, 1.9667])  # the scene's, 0.30 m behind
    for ahead_m, elbow_rad in ((0.30, GAP_ARRIVAL[0]), (0.45, GAP_ARRIVAL[0]), (0.58, -0.02)):
        gapped = for_gaps(config, 0.30, ahead_m, pinned)
        on_bar = pinned.inverse_kinematics(np.array([ahead_m, 0.0]))
        offsets = np.asarray(gapped.xf[:2]) - on_bar
        np.testing.assert_allclose(offsets, [own[0], elbow_rad], atol=1e-9)
        np.testing.assert_allclose(gapped.xf[2:], config.xf[2:])
        bf_xf = for_gaps(bf, 0.30, ahead_m, pinned, release).xf
        assert offsets[1] == pytest.approx(bf_xf[1] - on_bar[1], abs=1e-9)


def test_a_per_gap_release_lets_the_shell_come_a_little_closer_than_it_started(robot):
    """BF per gap: the hook shell's gap to the bar behind is capped 0.1 mm inside the
    release's own (hook_1's release at 0.45 m behind leaves the shell 0.46 mm off that bar,
    nearly tangent: held to 0.46 mm no one-pump plan converged), still clear of the bar; the
    bar ahead keeps the config's 5 mm. ZF starts hanging free, the shipped plans as before."""
    support = Support.HOOK_1
    pinned = robot.pinned(support)
    config = load_config(default_config_path("BF")).for_support(support)
    assert config.release_shell_margin_m == 0.0
    release = np.array([-0.7465, -1.5148, -0.4229, 1.5253])  # the scene's, 0.45 m behind
    gapped = for_gaps(config, 0.45, 0.45, pinned, release)
    assert gapped.release_shell_margin_m == pytest.approx(1e-4)
    damped = RobotModel(damping=True)
    held = SwingProblem(gapped.replace(release_shell_margin_m=0.0), support, damped)
    problem = SwingProblem(gapped, support, damped)
    at_release = held.shell_clearance_m(np.asarray(gapped.x0[:2]))
    assert 0.0 < at_release[0] < 1e-3  # the shell leaves the bar behind within a mm
    np.testing.assert_allclose(held.required_shell_gap_m(), [at_release[0], 0.005])
    np.testing.assert_allclose(problem.required_shell_gap_m(), [at_release[0] - 1e-4, 0.005])
    zf = load_config(default_config_path("ZF")).for_support(support)
    assert for_gaps(zf, 0.45, 0.45, pinned).release_shell_margin_m == 0.0


def test_for_gaps_refuses_backward_swings_and_unreachable_gaps(robot):
    pinned = robot.pinned(Support.HOOK_1)
    with pytest.raises(UsageError, match="FB ends behind"):
        for_gaps(load_config(default_config_path("FB")), 0.3, 0.3, pinned)
    with pytest.raises(UsageError, match=r"gaps 0\.300 m behind, 0\.700 m ahead"):
        for_gaps(load_config(default_config_path("ZF")), 0.3, 0.7, pinned)


@pytest.mark.parametrize("behavior", ["BF", "ZF"])
def test_for_gaps_from_a_shipped_plan_keeps_the_robots_pace(behavior: str, robot):
    """With ``guess_plan`` (trees/paper_ladder.yaml's gap_plan_pace: fast) the per-gap
    problem starts from that plan with IPOPT's warm options and keeps the config's 1.5-8 s
    duration bounds (BF 1.8-2.0 s, ZF 2.9 s), not the authors' 0.1 s intervals (T >= 3.9 s)."""
    pinned = robot.pinned(Support.HOOK_2)
    config = load_config(default_config_path(behavior)).for_support(Support.HOOK_2)
    release = np.array([-0.37, -2.28, -0.27, 1.6]) if behavior == "BF" else None
    gapped = for_gaps(config, 0.45, 0.30, pinned, release, guess_plan=f"{behavior}.hook_2.yaml")
    assert gapped.initial_guess_plan_by_support == {"hook_2": f"{behavior}.hook_2.yaml"}
    assert gapped.warm_start_from_plan
    assert (gapped.min_duration_s, gapped.max_duration_s) == (1.5, 8.0)
    assert gapped.time_step_bounds_s()[0] < 0.1  # T / 39 for T from 1.5 s
