"""The tick loop on a contact-free pinned backend: signs, endings, safety, logging."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from runner_support import PinnedBackend

from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.control.feedforward import FeedforwardController
from acromonk_bt.control.rollout import rollout
from acromonk_bt.estimation import ImuPassThrough
from acromonk_bt.metrics import METRIC_KEYS
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.runner import Outcome, Runner
from acromonk_bt.trajectory import Trajectory

RATE_HZ = 300.0


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def make_runner(
    tmp_path: Path, model: RobotModel, body: str, **backend_options
) -> tuple[Runner, PinnedBackend]:
    tree = tmp_path / "mission.yaml"
    tree.write_text(body, encoding="utf-8")
    mission = load_mission(tree)
    backend = PinnedBackend(model, mission.ladder, rate_hz=RATE_HZ, **backend_options)
    return Runner(mission, backend, ImuPassThrough(model), model), backend


@pytest.mark.parametrize(("support", "motor_torque_nm"), [("hook_1", 2.5), ("hook_2", -2.5)])
def test_release_torque_reaches_the_motor_with_the_supports_sign(
    tmp_path, model, support, motor_torque_nm
):
    runner, backend = make_runner(
        tmp_path,
        model,
        f"start: {{fixed_point: B, support_bar: 1, support: {support}}}\n"
        "root: {release: {kind: BR}}\n",
    )
    result = runner.run()
    assert result.outcome is Outcome.SUCCESS  # free of the bar, the elbow speeds up at once
    assert backend.applied[0] == pytest.approx(motor_torque_nm)
    assert backend.applied[-1] == 0.0 and backend.closed == 1
    # the release ends after >= 0.05 s, the first tick with dq2 > 1.45 rad/s
    assert result.log.time_s[result.log.n - 1] >= 0.05
    assert result.log.x[result.log.n - 1, 3] > 1.45
    assert result.log.x[result.log.n - 2, 3] <= 1.45 or result.log.time_s[result.log.n - 2] < 0.05


def test_a_support_switch_changes_the_motor_sign_in_the_same_tick(tmp_path, model):
    runner, backend = make_runner(
        tmp_path,
        model,
        "start: {fixed_point: B, support_bar: 1}\n"
        "root:\n  sequence:\n    memory: true\n    children:\n"
        "      - switch_support: {to: F}\n      - release: {kind: BR}\n",
    )
    result = runner.run()
    assert backend.applied[0] == pytest.approx(-2.5)  # the release runs hanging from hook_2
    assert result.final_bar == 2 and result.bars_advanced == 1
    assert result.log.support[0] == 2


def test_mission_timeout_stops_with_zero_torque(tmp_path, model):
    runner, backend = make_runner(
        tmp_path,
        model,
        "max_time_s: 0.5\nstart: {fixed_point: Z, support_bar: 1}\n"
        "root: {release: {kind: BR, timeout_s: 100.0, velocity_threshold_rad_s: 1000.0}}\n",
    )
    result = runner.run()
    assert result.outcome is Outcome.TIMEOUT and not result.success
    assert result.duration_s == pytest.approx(0.5, abs=1.5 / RATE_HZ)
    assert result.log.n <= result.log.capacity == math.ceil(0.5 * RATE_HZ) + 1
    assert backend.applied[-1] == 0.0 and backend.closed == 1


def test_tree_failure_names_the_failing_node(tmp_path, model):
    runner, backend = make_runner(
        tmp_path,
        model,
        "start: {fixed_point: Z, support_bar: 1}\n"
        "root:\n  sequence:\n    memory: true\n    children:\n"
        "      - idle: {duration_s: 0.1}\n      - at_fixed_point: {point: F}\n",
    )
    result = runner.run()
    assert result.outcome is Outcome.FAILURE
    assert "at F?" in result.message and "from bar 2" in result.message
    assert result.duration_s == pytest.approx(0.1, abs=1.5 / RATE_HZ)
    assert backend.applied[-1] == 0.0 and backend.closed == 1


def test_ctrl_c_mid_release_leaves_zero_torque_and_closes(tmp_path, model):
    runner, backend = make_runner(
        tmp_path,
        model,
        "start: {fixed_point: Z, support_bar: 1}\n"
        "root: {release: {kind: BR, velocity_threshold_rad_s: 1000.0}}\n",
        interrupt_at_tick=10,
    )
    result = runner.run()
    assert result.outcome is Outcome.INTERRUPTED
    assert backend.applied[:10] == [pytest.approx(2.5)] * 10
    assert backend.applied[-1] == 0.0 and backend.closed == 1


def test_no_node_commanding_means_zero_torque_never_a_stale_one(tmp_path, model):
    runner, _backend = make_runner(
        tmp_path,
        model,
        "start: {fixed_point: Z, support_bar: 1}\n"
        "root:\n  sequence:\n    memory: true\n    children:\n"
        "      - release: {kind: BR}\n"
        "      - timeout:\n          duration_s: 0.2\n"
        "          child: {failure_is_running: {child: {failure: {}}}}\n",
    )
    result = runner.run()
    assert result.outcome is Outcome.FAILURE  # the timeout fired, on mission time
    n_release = int(np.sum(np.abs(result.log.u_cmd_nm[: result.log.n]) > 0))
    assert n_release > 0
    assert np.all(result.log.u_cmd_nm[n_release : result.log.n] == 0.0)
    assert result.duration_s == pytest.approx(result.log.time_s[n_release] + 0.2, abs=0.02)


def test_safety_clamp_and_invalid_frames(tmp_path, model):
    runner, _ = make_runner(tmp_path, model, "root: {idle: {duration_s: 0.1}}\n")
    frame = runner.backend.reset(runner.mission.start)
    assert runner.safety_limit_nm == 3.5  # the hardware configs' motor limit, on every backend
    assert runner._safe(40.0, frame) == runner.safety_limit_nm
    assert runner._safe(-40.0, frame) == -runner.safety_limit_nm
    assert runner._safe(math.nan, frame) == 0.0
    invalid = frame._replace(valid=False)
    assert runner._safe(1.0, invalid) == 0.0


def test_feedforward_swing_on_the_exact_model_tracks_its_plan(tmp_path, model):
    """A plan that is the model's own response to a torque profile, flown open-loop on the
    same model: the logged errors must be those of integration and interpolation only."""
    pinned = model.pinned(Support.HOOK_1)
    duration_s, x0 = 1.0, np.array([0.3, -0.2, 0.0, 0.0])
    t = np.linspace(0.0, duration_s, 301)
    u = 0.4 * np.sin(3.0 * t)
    seed = Trajectory(t, np.tile(x0, (t.size, 1)), u)
    truth = rollout(FeedforwardController(), pinned, seed, x0, control_rate_hz=RATE_HZ)
    k = min(truth.time_s.size, t.size)
    plan = Trajectory(truth.time_s[:k], truth.x[:k], np.append(truth.u_nm, truth.u_nm[-1])[:k])
    for support in Support:
        plan.to_csv(tmp_path / f"plan.{support.value}.csv")
    runner, _backend = make_runner(
        tmp_path,
        model,
        f"start: {{x: {x0.tolist()}, support_bar: 1}}\n"
        "root: {swing: {behavior: BF, controller: feedforward, "
        "trajectory: 'plan.{support}.csv'}}\n",
    )
    result = runner.run()
    assert result.outcome is Outcome.SUCCESS
    (record,) = result.swings
    assert record.completed and not record.caught and not record.success
    metrics = result.swing_metrics[0]
    assert metrics.rms_pos_rad < 1e-3 and metrics.rms_vel_rad_s < 1e-2
    assert metrics.duration_s == pytest.approx(plan.duration_s, abs=1.5 / RATE_HZ)
    swing_ticks = result.log.swing[: result.log.n] == 0
    assert swing_ticks.sum() == pytest.approx(plan.duration_s * RATE_HZ, abs=2)
    report = result.report()
    assert set(report) == {"success", "bars_advanced", "recoveries", "totals", "swings", "catches"}
    assert report["catches"] == []  # no catch in this tree
    assert set(report["totals"]) == set(METRIC_KEYS)
    assert set(report["swings"][0]) == {"behavior", "controller", "success", *METRIC_KEYS}
    assert report["swings"][0]["behavior"] == "BF"
    assert report["swings"][0]["controller"] == "feedforward"


@pytest.mark.parametrize(
    ("subtree", "needs"), [("forward_brachiation", "forward"), ("backward_brachiation", "backward")]
)
def test_a_brachiation_that_cannot_start_says_where_the_robot_is(tmp_path, model, subtree, needs):
    """Mid-swing (the swing hook 0.35 m from bar 2, the elbow bent) the robot is at none of
    Z, B, F: the subtree fails at once, naming what it needs and where the robot is."""
    runner, backend = make_runner(
        tmp_path,
        model,
        "include: [lib/brachiation.yaml]\nladder: {n_bars: 4, spacing_m: 0.34}\n"
        "start: {x: [0.3, 1.2, 0.0, 0.0], support_bar: 1}\n"
        f"root: {{{subtree}: {{}}}}\n",
    )
    result = runner.run()
    assert result.outcome is Outcome.FAILURE and result.swings == []
    assert f"'{needs} brachiation starts at Z, B or F'" in result.message
    hook_yz = model.pinned(Support.HOOK_1).frame_position("hook_2", np.array([0.3, 1.2]))
    behind, ahead = (np.linalg.norm(hook_yz - [y, 0.0]) for y in (-0.34, 0.34))
    where = f"hook_1 on bar 1, hook_2 {behind:.3f} m from bar 0 and {ahead:.3f} m from bar 2"
    assert where in result.message
    assert "q2 = 1.20 rad" in result.message and "B, F need" in result.message
    assert backend.applied[-1] == 0.0


def test_the_clamp_is_the_missions_motor_limit_and_never_above_it(tmp_path, model):
    """FR's built-in kick asks -3.5 N m: the runner sends at most the mission's limit."""
    runner, backend = make_runner(
        tmp_path,
        model,
        "motor_limit_nm: 2.0\nstart: {fixed_point: F, support_bar: 1}\n"
        "root: {release: {kind: FR, torque_nm: 2.0}}\n",
    )
    assert runner.safety_limit_nm == 2.0
    runner.run()
    assert backend.applied[0] == pytest.approx(-2.0)  # hook_1's motor sign is +1
    assert max(abs(u) for u in backend.applied) == pytest.approx(2.0)
    wider = Runner(runner.mission, backend, ImuPassThrough(model), model, safety_limit_nm=9.0)
    assert wider.safety_limit_nm == 2.0
