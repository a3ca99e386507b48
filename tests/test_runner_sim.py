"""Nodes and runner on the MuJoCo scene: releases and catches out of contact, `acromonk run`,
and the missions end to end."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from py_trees.common import Status

from acromonk_bt.behaviors.conditions import SwingHookHolds
from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.cli import main
from acromonk_bt.estimation import ImuPassThrough
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.eval.release import release_state
from acromonk_bt.metrics import METRIC_KEYS
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.store import read_sidecar
from acromonk_bt.resources import resource_path
from acromonk_bt.runner import STATUS_CODE, Outcome, Runner
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig
from acromonk_bt.sim.wrappers import IMPULSE_DURATION_S, Impulse


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def mission_from_text(tmp_path: Path, text: str, name: str = "mission.yaml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return load_mission(path)


def fly(tmp_path: Path, model: RobotModel, text: str, seed: int = 0):
    """The IMU pass-through, no sensor noise: the node's own physics."""
    mission = mission_from_text(tmp_path, text)
    backend = SimBackend(SimConfig(scene=SceneConfig(ladder=mission.ladder)))
    result = Runner(mission, backend, ImuPassThrough(model), model).run(seed=seed)
    return result, backend.ground_truth()


def fly_as_run(mission, seed: int = 0):
    """As `acromonk run` flies it: the scene's sensor noise, the EKF in the loop."""
    backend = SimBackend(SimConfig(scene=SceneConfig(ladder=mission.ladder), seed=seed))
    estimator = ImuEncoderEkf(RobotModel(damping=True))
    result = Runner(mission, backend, estimator, RobotModel()).run(seed=seed)
    return result, backend.ground_truth()


@pytest.mark.parametrize("support", list(Support))
def test_br_frees_the_back_hook_and_keeps_the_support_hook_seated(tmp_path, model, support):
    result, truth = fly(
        tmp_path,
        model,
        f"ladder: {{n_bars: 4, spacing_m: 0.34}}\n"
        f"start: {{fixed_point: B, support_bar: 1, support: {support.value}}}\n"
        "root: {sequence: {memory: true, children: [{release: {kind: BR}}, "
        "{idle: {duration_s: 0.05}}]}}\n",
    )
    assert result.outcome is Outcome.SUCCESS
    assert truth.seated_bar[support] == 1 and truth.seated_bar[support.other] is None
    released = np.flatnonzero(result.log.u_cmd_nm[: result.log.n] == 0.0)[0]
    # the paper: >= 0.05 s at 2.5 N m; the robot's log releases in about 0.11 s
    assert 0.05 <= result.log.time_s[released] <= 0.15


MOTOR_LIMIT_NM = 3.5  # the qdd100 as configs/*.yaml limit it: every command stays within


# FR, and after a jam a rest at zero torque before each of three more tries: the shipped
# subtree itself (trees/lib/brachiation.yaml), which the missions below include
FRONT_RELEASE = "{front_release: {}}"
INCLUDE_LIBRARY = "include: [lib/brachiation.yaml]\n"


def fly_fr(tmp_path: Path, support: Support, seed: int, rest_s: float):
    """FR from F after ``rest_s`` at rest (as after a catch), as `acromonk run` flies it (EKF,
    the scene's sensor noise), retried as trees/lib/brachiation.yaml does, then 0.2 s idle."""
    mission = mission_from_text(
        tmp_path,
        f"{INCLUDE_LIBRARY}ladder: {{n_bars: 4, spacing_m: 0.34}}\n"
        f"start: {{fixed_point: F, support_bar: 1, support: {support.value}}}\n"
        "root: {sequence: {memory: true, children: ["
        f"{{idle: {{duration_s: {rest_s}}}}}, "
        f"{FRONT_RELEASE}, "
        "{idle: {duration_s: 0.2}}]}}\n",
        f"fr_{support.value}_{seed}.yaml",
    )
    return fly_as_run(mission, seed)


def fr_released(result, truth, support: Support) -> bool:
    """The front hook is off its bar and the support hook seated on its own."""
    return (
        result.outcome is Outcome.SUCCESS
        and truth.seated_bar[support] == 1
        and truth.touching_bars[support.other] == ()
    )


def test_fr_frees_the_front_hook_within_the_motor_limit(tmp_path):
    """hook_1 (the arm of the robot's log FB_pd_1x_): every start frees the front hook with
    the support hook seated, every command within the motor's 3.5 N m, and the release hands
    over with the elbow 0.1-0.2 rad past F's angle, opening fast (the robot: 0.18 rad past F,
    dq2 5.8 rad/s; the paper's x_FR0 dq2 4.68 rad/s). hook_2: see the campaign below."""
    support = Support.HOOK_1
    q2_f = RobotModel().pinned(support).inverse_kinematics(np.array([0.34, 0.0]))[1]
    for seed, rest_s in enumerate((0.0, 0.05, 0.2, 0.5, 1.0)):
        result, truth = fly_fr(tmp_path, support, seed, rest_s)
        assert fr_released(result, truth, support), (seed, result.message)
        u = result.log.u_cmd_nm[: result.log.n]
        assert np.abs(u).max() <= MOTOR_LIMIT_NM, seed
        handover = np.flatnonzero(u != 0.0)[-1] + 1
        x = result.log.x[handover]
        assert 0.1 <= x[1] - q2_f <= 0.2, (seed, x)
        assert x[3] > 4.0, (seed, x)


@pytest.mark.slow
@pytest.mark.parametrize("support", list(Support))
def test_fr_campaign_within_the_motor_limit(tmp_path, support):
    """Issue 15, item 4: FR within 3.5 N m frees the front hook with the support hook seated
    from >= 19 of 20 starts (0-1 s at rest in F, seeds 0-19). Measured on mujoco 4.1.0:
    hook_1 20/20, hook_2 19/20 (seed 0 fails), with or without front_release's rest."""
    wins = 0
    for seed in range(20):
        result, truth = fly_fr(tmp_path, support, seed, round(seed / 19, 3))
        assert np.abs(result.log.u_cmd_nm[: result.log.n]).max() <= MOTOR_LIMIT_NM, seed
        wins += fr_released(result, truth, support)
    assert wins >= 19


def test_hook_1s_fb_plan_starts_where_fr_leaves_the_robot():
    """trajectories/FB.yaml's x0_by_support for hook_1 is FR's release state (eval.release,
    seeds 0-9): two seeds land within the release's own scatter of it (20 starts handed
    over at dq1 -0.2..1.2 and dq2 5.7..6.9 rad/s), the elbow 0.1-0.13 rad past F. (hook_2's
    plan starts elsewhere, measured: trajectories/FB.yaml.)"""
    support = Support.HOOK_1
    x0 = release_state(RobotModel(), 0.34, 0.34, support, seeds=range(2), kind="FR")
    planned = read_sidecar(resource_path("trajectories", f"FB.{support.value}.yaml"))["config"]
    assert x0[:2] == pytest.approx(planned["x0"][:2], abs=0.01)
    assert x0[2] == pytest.approx(planned["x0"][2], abs=1.0)
    assert x0[3] == pytest.approx(planned["x0"][3], abs=0.6)
    q2_f = RobotModel().pinned(support).inverse_kinematics(np.array([0.34, 0.0]))[1]
    assert 0.1 <= x0[1] - q2_f <= 0.13


def test_br_where_the_bar_behind_jams_the_hook_is_tried_again_harder():
    """At 0.22 m behind, hook_1 supporting, +2.5 N m stalls the elbow (q2 -2.41 rad, the swing
    hook still on the bar after 1 s); the missions' second BR at +3.0 N m lifts it, with the
    support hook on its bar (release_state raises otherwise) and the elbow opening. At the
    0.34 m ladder the first BR lifts, so the release BF's plan starts from is unchanged."""
    model = RobotModel()
    jammed = release_state(model, 0.22, 0.45, Support.HOOK_1, seeds=range(1))
    assert jammed[3] > 1.45  # BR's success threshold: the elbow is opening
    planned = read_sidecar(resource_path("trajectories", "BF.hook_1.yaml"))["config"]["x0"]
    x0 = release_state(model, 0.34, 0.34, Support.HOOK_1, seeds=range(1))
    assert x0[:2] == pytest.approx(planned[:2], abs=0.01)


@pytest.mark.parametrize("support", list(Support))
def test_fc_seats_the_hook_on_the_bar_ahead_and_the_support_switches(tmp_path, model, support):
    q = model.pinned(support).inverse_kinematics(np.array([0.34, 0.01]))  # 1 cm above
    result, truth = fly(
        tmp_path,
        model,
        "ladder: {n_bars: 4, spacing_m: 0.34}\n"
        f"start: {{x: [{q[0]}, {q[1]}, 0.0, 0.0], support_bar: 1, support: {support.value}}}\n"
        "root:\n  sequence:\n    memory: true\n    children:\n"
        "      - catch: {kind: FC}\n      - idle: {duration_s: 0.3}\n"
        "      - at_fixed_point: {point: F}\n      - switch_support: {to: F}\n"
        "      - at_fixed_point: {point: B}\n",
    )
    assert result.outcome is Outcome.SUCCESS, result.message
    assert result.final_bar == 2
    assert truth.seated_bar == {support: 1, support.other: 2}


def test_acromonk_run_writes_the_report_and_exits_by_outcome(tmp_path, capsys):
    ok = tmp_path / "ok.yaml"
    ok.write_text("root: {release: {kind: BR}}\n", encoding="utf-8")
    report = tmp_path / "report.json"
    assert main(["run", "--tree", str(ok), "--json", str(report)]) == 0
    data = json.loads(report.read_text(encoding="utf-8"))
    assert set(data) == {"success", "bars_advanced", "recoveries", "totals", "swings", "catches"}
    assert data["success"] is True and data["bars_advanced"] == 0 and data["swings"] == []
    assert data["catches"] == []
    assert set(data["totals"]) == set(METRIC_KEYS)
    # the measured torque, with the default sensors' 0.05 N m noise
    assert data["totals"]["max_torque_nm"] == pytest.approx(2.5, abs=0.25)
    out = capsys.readouterr().out
    assert "success" in out and "total" in out
    bad = tmp_path / "bad.yaml"
    bad.write_text("root: {at_fixed_point: {point: F}}\n", encoding="utf-8")
    assert main(["run", "--tree", str(bad), "--json", str(report)]) == 1
    assert json.loads(report.read_text(encoding="utf-8"))["success"] is False
    assert list(tmp_path.glob(".report.json.*")) == []  # no temporary file left behind


@pytest.mark.parametrize("controller", ["pd", "tvlqr"])
def test_single_bf_reaches_the_next_bar(tmp_path, controller, capsys):
    """The quick mission test: one BR -> BF -> FC -> switch from B on bar 1, hook_1 support."""
    report = tmp_path / "report.json"
    tree = str(resource_path("trees", "single_bf.yaml"))
    args = ["run", "--tree", tree, "--controller", controller, "--json", str(report)]
    assert main(args) == 0
    data = json.loads(report.read_text(encoding="utf-8"))
    assert data["bars_advanced"] == 1 and data["recoveries"] == 0
    assert [s["success"] for s in data["swings"]] == [True]
    (catch,) = data["catches"]  # FC's seat phase: the hook seated during the paper's push
    assert set(catch) == {
        "kind",
        "seated",
        "offset_m",
        "pushes",
        "seat_s",
        "push_s",
        "seat_energy_j",
        "push_energy_j",
    }
    assert catch["kind"] == "FC" and catch["seated"] and catch["pushes"] == 0
    assert catch["offset_m"] <= 0.003 and catch["seat_s"] < 0.05


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["pd", "tvlqr"])
def test_forward_5x_succeeds_in_nine_of_ten_seeds(tmp_path, controller, capsys):
    wins = 0
    for seed in range(10):
        report = tmp_path / f"{controller}_{seed}.json"
        code = main(["run", "--controller", controller, "--seed", str(seed), "--json", str(report)])
        data = json.loads(report.read_text(encoding="utf-8"))
        wins += code == 0 and data["bars_advanced"] == 5
    assert wins >= 9


@pytest.mark.slow
def test_recovery_demo_succeeds_in_nine_of_ten_seeds(tmp_path, capsys):
    """As shipped (PD brachiations, TVLQR recovery): measured 10/10 seeds; with
    --recovery-controller pd 9/10 (the first ZF lands in 8; with the 4.1 s ZF plans 7/10,
    the ZF arriving short and jamming under the bar)."""
    tree = str(resource_path("trees", "recovery_demo.yaml"))
    wins = 0
    for seed in range(10):
        report = tmp_path / f"recovery_{seed}.json"
        args = ["run", "--tree", tree, "--seed", str(seed), "--no-record", "--json", str(report)]
        code = main(args)
        data = json.loads(report.read_text(encoding="utf-8"))
        wins += code == 0 and data["bars_advanced"] == 3 and data["recoveries"] == 1
    assert wins >= 9


@pytest.mark.parametrize("support", list(Support))
def test_one_backward_brachiation_lands_on_the_bar_behind(tmp_path, support):
    """FR -> FB (tvlqr) -> BC -> switch from F on bar 2, as backward_brachiation flies it
    (1 s pause, FR retried), EKF and the scene's sensor noise: the back hook seats on bar 1
    and the front hook (the old support) is off bar 2's neighbour, ground truth."""
    mission = mission_from_text(
        tmp_path,
        f"{INCLUDE_LIBRARY}ladder: {{n_bars: 4, spacing_m: 0.34}}\n"
        f"start: {{fixed_point: F, support_bar: 2, support: {support.value}}}\n"
        "root:\n  sequence:\n    memory: true\n    children:\n"
        "      - at_fixed_point: {point: F}\n      - idle: {duration_s: 1.0}\n"
        f"      - {FRONT_RELEASE}\n"
        "      - swing: {behavior: FB, controller: tvlqr}\n"
        "      - catch: {kind: BC}\n      - idle: {duration_s: 0.3}\n"
        "      - at_fixed_point: {point: B}\n      - switch_support: {to: B}\n"
        "      - at_fixed_point: {point: F}\n",
    )
    result, truth = fly_as_run(mission)
    assert result.outcome is Outcome.SUCCESS, result.message
    assert result.final_bar == 1
    assert truth.seated_bar == {support: 2, support.other: 1}


@pytest.mark.parametrize("support", list(Support))
def test_the_backward_recovery_lands_from_rest_in_z(tmp_path, support):
    """Z -> ZB (tvlqr) -> BC from 3 s at rest on bar 2: the back hook seats on bar 1 (ground
    truth). Seeds 0-9 (tvlqr): 10/10 on either arm (docs/trees.md, "Known limits")."""
    mission = mission_from_text(
        tmp_path,
        "ladder: {n_bars: 4, spacing_m: 0.34}\n"
        f"start: {{fixed_point: Z, support_bar: 2, support: {support.value}}}\n"
        "root:\n  sequence:\n    memory: true\n    children:\n"
        "      - idle: {duration_s: 3.0}\n      - at_fixed_point: {point: Z}\n"
        "      - swing: {behavior: ZB, controller: tvlqr, recovery: true}\n"
        "      - catch: {kind: BC}\n      - idle: {duration_s: 0.3}\n"
        "      - at_fixed_point: {point: B}\n",
    )
    result, truth = fly_as_run(mission)
    assert result.outcome is Outcome.SUCCESS, result.message
    assert truth.seated_bar == {support: 2, support.other: 1}


@pytest.mark.slow
@pytest.mark.parametrize(
    "controller",
    [
        "tvlqr",
        pytest.param(
            "pd",
            marks=pytest.mark.xfail(
                strict=True,
                reason="measured 8/10: seed 0 fails after three recoveries (the ZB recoveries "
                "land in seeds 1, 2, 6 and 9), seed 6 ends hanging from bar 2 while the tree "
                "counts bar 1 (end_seated fails it; main's bar check passed it); PD's FB "
                "plans' end states are aimed for TVLQR",
            ),
        ),
    ],
)
def test_backward_3x_campaign(tmp_path, controller):
    """Issue 6 / 16: FR -> FB -> BC three times, bar 4 -> 1, seeds 0-9, every command within
    the motor's 3.5 N m (the paper could not make backward brachiation reliable on the
    robot). Measured on mujoco 4.1.0 with tvlqr: 10/10, no recovery, 16.6 s, 17.6 J; pd 9/10
    (seed 0 fails), 11 recoveries; every command <= 3.5 N m (FR), the FB swings <= 2.0 N m."""
    tree = str(resource_path("trees", "backward_3x.yaml"))
    wins = 0
    for seed in range(10):
        report = tmp_path / f"{controller}_{seed}.json"
        log = tmp_path / f"{controller}_{seed}.csv"
        args = ["run", "--tree", tree, "--controller", controller, "--seed", str(seed)]
        code = main([*args, "--no-record", "--json", str(report), "--log", str(log)])
        data = json.loads(report.read_text(encoding="utf-8"))
        commanded = np.loadtxt(log, delimiter=",", skiprows=1, usecols=10)  # u_cmd_nm
        assert np.abs(commanded).max() <= MOTOR_LIMIT_NM, seed
        wins += code == 0 and data["bars_advanced"] == -3
    assert wins >= 10


@pytest.mark.slow
def test_there_and_back_campaign(tmp_path):
    """Issue 16: three forward, three backward, two forward brachiations as the shipped
    subtrees compose them (trees/there_and_back.yaml, tvlqr), seeds 0-9. Measured on mujoco
    4.1.0 with FR within 3.5 N m and the 1.9 s BF plans: 10 of 10, 37.9 s and 29.6 J on
    average; 9 with no recovery, every swing landing where the tree expects (support bar 1
    -> 4 -> 0 -> 3); in seed 6 an FB missed and a ZB recovery brought the robot back onto
    the bar behind; in seed 0 a jammed FR was tried again after front_release's rest."""
    tree = str(resource_path("trees", "there_and_back.yaml"))
    wins = clean = 0
    for seed in range(10):
        report = tmp_path / f"there_and_back_{seed}.json"
        args = ["run", "--tree", tree, "--seed", str(seed), "--no-record", "--json", str(report)]
        code = main(args)
        data = json.loads(report.read_text(encoding="utf-8"))
        behaviors = [s["behavior"] for s in data["swings"]]
        wins += code == 0 and data["bars_advanced"] == 2
        clean += code == 0 and behaviors == FORWARD_BACK_FORWARD
    assert wins >= 10 and clean >= 9


FORWARD_BACK_FORWARD = ["BF"] * 3 + ["FB"] * 3 + ["BF"] * 2


def test_recovery_demo_swings_up_from_z_onto_the_next_bar_and_brachiates_on(tmp_path):
    """From Z on bar 1: ZF (recovery) + FC onto bar 2, then BR -> BF -> FC twice, to bar 4;
    as `acromonk run` flies it (EKF, the scene's sensor noise), checked in the ground truth."""
    result, truth = fly_as_run(load_mission(resource_path("trees", "recovery_demo.yaml")))
    assert result.outcome is Outcome.SUCCESS, result.message
    assert result.final_bar == 4
    assert [(s.behavior, s.support, s.recovery) for s in result.swings] == [
        ("ZF", "hook_1", True),
        ("BF", "hook_2", False),
        ("BF", "hook_1", False),
    ]
    assert all(s.completed and s.caught for s in result.swings)
    assert truth.seated_bar == {Support.HOOK_2: 4, Support.HOOK_1: 3}


def test_a_push_that_makes_the_first_catch_miss_is_recovered_and_the_mission_ends_on_bar_3():
    """Issue 6: 0.6 N s backwards on the swing arm (link_2) 0.7 s into the first BF swing
    (it runs 1.09-5.5 s) makes FC miss; the robot hangs in Z from bar 1, settles, recovers
    ZF -> FC onto bar 2 and brachiates on to bar 3. Measured: seeds 0-3 all recover (the ZF
    starts at 18.7-19.9 s); 0.3 N s also misses and recovers (seeds 0-2). A push at 2.2 s
    instead fell off the ladder (seed 0): recovery cannot help a robot that is off the bar."""
    mission = load_mission(Path(__file__).parent / "data" / "trees" / "impulse_2x.yaml")
    sim = SimBackend(SimConfig(scene=SceneConfig(ladder=mission.ladder), seed=1))
    force_y_n = -0.6 / IMPULSE_DURATION_S
    backend = Impulse(sim, at_s=1.8, force_yz_n=(force_y_n, 0.0))
    estimator = ImuEncoderEkf(RobotModel(damping=True))
    result = Runner(mission, backend, estimator, RobotModel()).run(seed=1)
    assert result.outcome is Outcome.SUCCESS, result.message
    assert result.recoveries >= 1 and result.final_bar == 3
    assert [(s.behavior, s.recovery, s.caught) for s in result.swings] == [
        ("BF", False, False),
        ("ZF", True, True),
        ("BF", False, True),
    ]
    assert sim.ground_truth().seated_bar == {Support.HOOK_1: 3, Support.HOOK_2: 2}


def test_a_forward_then_a_backward_brachiation_pass_the_turn(tmp_path):
    """The shipped subtrees compose as written: forward_brachiation ends in B on bar 2,
    which backward_brachiation takes as F on bar 1 from the other hook; its FB flies from
    hook_1, the arm that did not just land, and the hooks end on bars 0 and 1 (ground
    truth), as they started. EKF, the scene's sensor noise, tvlqr as there_and_back."""
    mission = mission_from_text(
        tmp_path,
        "include: [lib/brachiation.yaml]\n"
        "ladder: {n_bars: 4, spacing_m: 0.34}\n"
        "start: {fixed_point: B, support_bar: 1, support: hook_1}\n"
        "max_time_s: 60\n"
        "root:\n  sequence:\n    memory: true\n    children:\n"
        "      - forward_brachiation: {controller: tvlqr, pause_s: 1.0}\n"
        "      - backward_brachiation: {controller: tvlqr, pause_s: 1.0}\n",
    )
    result, truth = fly_as_run(mission)
    assert result.outcome is Outcome.SUCCESS, result.message
    assert [(s.behavior, s.support, s.success) for s in result.swings] == [
        ("BF", "hook_1", True),
        ("FB", "hook_1", True),
    ]
    assert result.final_bar == 0 and result.recoveries == 0
    assert truth.seated_bar == {Support.HOOK_2: 0, Support.HOOK_1: 1}


def test_a_catch_that_leaves_the_robot_on_its_swing_hook_is_recovered_from_that_hook(tmp_path):
    """The induced miss: in F on bars 1 and 2 (as after the FC of a BF from bar 1), a
    -3 N m kick for 0.1 s throws hook_1 back off bar 1 and the robot hangs from hook_2 on
    bar 2 (ground truth), while the tree still believes hook_1 supports on bar 1. The
    shipped recover_forward, from the EKF's estimate only, must find that hook_2 holds, make
    it the support on bar 2 and fly its recovery swing (ZB, onto bar 1) from hook_2; the
    old tree flew ZF from hook_1. Measured (seed 0): the decision at 25.15 s, once settled
    (the EKF's q1 3.12 rad; the centre of mass 0.01 rad off the vertical below hook_2); the
    ZB from hook_2 then misses, twice: it starts with the robot still swinging (dq1 -0.09
    rad/s) and brings hook_1 7 mm under bar 1 (docs/trees.md, "Which hook holds"). The
    test stops during the first ZB."""
    mission = mission_from_text(
        tmp_path,
        "include: [lib/brachiation.yaml]\n"
        "ladder: {n_bars: 4, spacing_m: 0.34}\n"
        "start: {fixed_point: F, support_bar: 1, support: hook_1}\n"
        "max_time_s: 40\n"
        "root:\n  sequence:\n    memory: true\n    children:\n"
        "      - idle: {duration_s: 0.5}\n"
        "      - failure_is_success:\n          child:\n            release:\n"
        "              {kind: FR, kick_torque_nm: -3.0, kick_s: 0.1, kick_travel_rad: 3.0,\n"
        "               torque_nm: 0.0, timeout_s: 0.11}\n"
        "      - idle: {duration_s: 6.0}\n"
        "      - recover_forward: {controller: tvlqr}\n",
    )
    sim = SimBackend(SimConfig(scene=SceneConfig(ladder=mission.ladder), seed=0))
    runner = Runner(mission, sim, ImuEncoderEkf(RobotModel(damping=True)), RobotModel())
    # the let-go, in the ground truth, 6.6 s in: hook_2 alone on bar 2
    truth_after_kick = []
    tick = runner.tick

    def watch(frame, u_prev_nm):
        if not truth_after_kick and frame.time_s >= 6.5:
            truth_after_kick.append(sim.ground_truth().seated_bar)
        return tick(frame, u_prev_nm)

    runner.tick = watch
    result = runner.run(seed=0)
    assert truth_after_kick == [{Support.HOOK_1: None, Support.HOOK_2: 2}]
    (holds,) = [i for i, n in enumerate(result.log.nodes) if isinstance(n, SwingHookHolds)]
    assert (result.log.node_status[: result.log.n, holds] == STATUS_CODE[Status.SUCCESS]).any()
    assert [(s.behavior, s.support, s.recovery) for s in result.swings][:1] == [
        ("ZB", "hook_2", True)
    ]
    assert result.final_bar == 2
