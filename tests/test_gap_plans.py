"""Per-gap plans on an irregular ladder (trees/irregular_ladder.yaml): the swing picks the
plan made for the gaps around its support bar, a missing plan is a one-line error naming the
command that makes it, and a swing across a gap far from 0.34 m lands in the contact scene."""

from __future__ import annotations

import csv
import itertools
import json
import shutil
from pathlib import Path

import numpy as np
import py_trees
import pytest

from acromonk_bt.behaviors import keys
from acromonk_bt.behaviors.actions import Swing
from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.cli import main
from acromonk_bt.control.plans import gap_plan_stem, gaps_by_bar
from acromonk_bt.errors import UsageError
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.store import read_sidecar
from acromonk_bt.resources import resource_path
from acromonk_bt.runner import Outcome, Runner
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig
from acromonk_bt.trajectory import Trajectory

TREE = resource_path("trees", "irregular_ladder.yaml")
PLANS = resource_path("trajectories", "irregular_ladder")
# missions of 10 (seeds 0-9) that reach bar 5, as measured (docs/trees.md)
MIN_WINS = {"tvlqr": 10, "pd": 9}
# the shipped missions that fly per-gap plans, each from its own folder of plans
LADDER_MISSIONS = ("irregular_ladder", "range_ladder", "paper_ladder")
# how far BF's plan may start from the bar behind: the release state's groove. The 3 N m BR
# that frees hook_1 from the jam at 0.22 m hands over 27 mm off (dq2 5.5 rad/s).
START_OFF_BAR_M = {"irregular_ladder": 0.015, "range_ladder": 0.03, "paper_ladder": 0.03}
RANGE_TREE = resource_path("trees", "range_ladder.yaml")
PAPER_TREE = resource_path("trees", "paper_ladder.yaml")
PAPER_PLANS = resource_path("trajectories", "paper_ladder")


def test_gaps_by_bar_and_plan_names():
    ladder = Ladder((0.0, 0.30, 0.55, 1.00))
    gaps = gaps_by_bar(ladder)
    assert list(gaps) == [1, 2]  # bars 0 and 3 have no bar on one side
    np.testing.assert_allclose(gaps[1], (0.30, 0.25), atol=1e-12)
    np.testing.assert_allclose(gaps[2], (0.25, 0.45), atol=1e-12)
    assert gap_plan_stem("BF", *gaps[2]) == "BF.250-450mm"  # 0.55 - 0.30 is 0.25000000000000006


@pytest.mark.parametrize("name", LADDER_MISSIONS)
def test_the_shipped_gap_plans_solved_and_keep_the_hook_shell_out_of_the_bars(name):
    """Every plan the mission needs, as its sidecar reports it: IPOPT converged, torque and
    state within limits, and on the 1 kHz samples the hook shell never inside a bar."""
    ladder = load_mission(resource_path("trees", f"{name}.yaml")).ladder
    plans = resource_path("trajectories", name)
    for behavior in ("BF", "ZF"):
        for behind_m, ahead_m in gaps_by_bar(ladder).values():
            for support in Support:
                stem = gap_plan_stem(behavior, behind_m, ahead_m)
                meta = read_sidecar(plans / f"{stem}.{support.value}.yaml")
                assert meta["ipopt_status"] == "Solve_Succeeded"
                assert meta["config"]["spacing_behind_m"] == pytest.approx(behind_m)
                assert meta["config"]["ladder_spacing_m"] == pytest.approx(ahead_m)
                checks = meta["checks"]
                assert checks["peak_torque_nm"] <= 3.0 and checks["max_state_limit_ratio"] <= 1.0
                assert checks["min_shell_gap_m"] >= 0.0


# Issue 16's durations per plan: BF one pump of at most 2.0 s, ZF no longer than the authors'
# 3.01 s swing-up. The plans that do not reach theirs, with the reason measured (written
# beside the configs, trajectories/README.md "Per-gap plans that miss their target"):
PACE_S = {"BF": 2.0, "ZF": 3.01}
NOT_AT_PACE = {
    # onto 0.58 m: hook_1 3.033 s from ZF.hook_1.yaml; hook_2 from no plan (300 iterations
    # or infeasible, the torque at 3.0 N m), straight line 4.16 s
    ("paper_ladder", "ZF.300-580mm.hook_1.yaml"),
    ("paper_ladder", "ZF.300-580mm.hook_2.yaml"),
}


@pytest.mark.parametrize("name", LADDER_MISSIONS)
def test_the_shipped_gap_plans_fly_at_the_robots_pace(name):
    """Every per-gap plan within its behaviour's duration target but those named, with
    their reason, in NOT_AT_PACE (which must still miss it: a plan that meets its target
    leaves the list)."""
    plans = resource_path("trajectories", name)
    for plan in sorted(plans.glob("*.yaml")):
        duration_s = read_sidecar(plan)["duration_s"]
        at_pace = duration_s <= PACE_S[plan.name.split(".")[0]]
        assert at_pace != ((name, plan.name) in NOT_AT_PACE), (plan.name, duration_s)


def _swings(mission, model: RobotModel) -> dict[str, Swing]:
    py_trees.blackboard.Blackboard.clear()
    tree = mission.build()
    swings = {node.behavior: node for node in tree.iterate() if isinstance(node, Swing)}
    for node in swings.values():
        node.setup(model=model, ladder=mission.ladder)
    return swings


def test_the_mission_ladder_has_clearly_uneven_gaps():
    gaps = load_mission(TREE).ladder.spacings_m()
    assert gaps.max() - gaps.min() >= 0.15  # not 0.34 m give or take a centimetre


def test_the_range_ladder_flies_the_narrow_end_of_the_papers_gaps():
    """0.22 m, the paper's narrowest bar spacing, is a gap behind a support bar: BR leaves it
    (its second, 3 N m try) and a BF flies on from it."""
    gaps = load_mission(RANGE_TREE).ladder.spacings_m()
    assert gaps.min() == pytest.approx(0.22) and gaps[0] == pytest.approx(0.22)


def test_the_paper_ladder_has_the_issues_gaps():
    """Issue 16: a ladder with the paper's ends (0.22, 0.58 m) and a step onto a nearer bar
    (0.45 -> 0.30 m), its plans at the robot's pace (each from a shipped 0.34 m plan)."""
    mission = load_mission(PAPER_TREE)
    gaps = [round(g, 3) for g in mission.ladder.spacings_m()]
    steps = list(itertools.pairwise(gaps))
    assert 0.22 in gaps and 0.58 in gaps and (0.45, 0.30) in steps
    assert mission.params["gap_plan_pace"] == "fast"
    # one pump (1.8-2.0 s), not the 4.4 s straight-line plans
    for plan in resource_path("trajectories", "paper_ladder").glob("BF.*.yaml"):
        assert read_sidecar(plan)["duration_s"] <= 2.0, plan.name


@pytest.mark.parametrize("name", LADDER_MISSIONS)
def test_each_swing_flies_the_plan_made_for_the_gaps_at_its_support_bar(name):
    """For every support bar and arm, the plan BF (and ZF) flies ends and starts at *this*
    bar's neighbours: the groove within 55 mm of the bar ahead and above it at the plan's
    end (the arc approach), and for BF within 15 mm of the bar behind at its start (the
    release state; 30 mm after the jammed BR at 0.22 m). The ladder's gaps differ by 0.10 m
    or more: another gap's plan is far off."""
    mission = load_mission(resource_path("trees", f"{name}.yaml"), params={"controller": "pd"})
    plans = resource_path("trajectories", name)
    model = RobotModel()
    swings = _swings(mission, model)
    # the ZB that returns the robot to B from a swing hook that holds the bar ahead (the
    # recovery's rare branch) flies the shipped 0.34 m plan: no per-gap ZB plans exist
    assert swings.pop("ZB").gap_plans == ""
    assert set(swings) == {"BF", "ZF"}
    bb = py_trees.blackboard.Client(name="test")
    for key in (keys.BAR, keys.SUPPORT, keys.TIME_S, keys.SWINGS, keys.ACTIVE_SWING):
        bb.register_key(key=key, access=py_trees.common.Access.WRITE)
    bb.register_key(key=keys.RECOVERIES, access=py_trees.common.Access.WRITE)
    bb.set(keys.RECOVERIES, 0)
    bb.set(keys.TIME_S, 0.0)
    bb.set(keys.SWINGS, [])
    bb.set(keys.ACTIVE_SWING, -1)
    bars_m = np.asarray(mission.ladder.bar_positions_m)
    for bar, (behind_m, ahead_m) in gaps_by_bar(mission.ladder).items():
        for support in Support:
            pinned = model.pinned(support)
            bb.set(keys.BAR, bar)
            bb.set(keys.SUPPORT, support)
            for behavior, node in swings.items():
                node.initialise()
                plan = node._plan
                assert plan is not None
                plan_name = f"{gap_plan_stem(behavior, behind_m, ahead_m)}.{support.value}.csv"
                np.testing.assert_array_equal(plan.x, node._plans[bar, support].x)
                assert (plans / plan_name).is_file()
                end = pinned.frame_position(pinned.swing_hook, plan.xf[:2])
                ahead = np.array([bars_m[bar + 1] - bars_m[bar], 0.0])
                # 55 mm: at 0.58 m the arc approach's 0.08 rad shoulder offset puts the
                # groove 50.7 mm off (the bar further out on the arm's arc; ZF, and BF 40.7
                # mm with its elbow 0.035 rad straighter, retarget.GAP_ARRIVAL_ELBOW_BY_AHEAD)
                assert np.linalg.norm(end - ahead) <= 0.055
                assert end[1] > 0.015  # above the bar, coming down onto it
                if behavior == "BF":
                    start = pinned.frame_position(pinned.swing_hook, plan.x0[:2])
                    behind = np.array([bars_m[bar - 1] - bars_m[bar], 0.0])
                    assert np.linalg.norm(start - behind) <= START_OFF_BAR_M[name]
                node.terminate(py_trees.common.Status.INVALID)


def _one_forward_mission(
    tmp_path: Path, ladder: Ladder, gap_plans: str, start: str, controller: str = "tvlqr"
) -> Path:
    """A forward brachiation from ``start`` on ``ladder`` with per-gap plans."""
    tree = tmp_path / "mission.yaml"
    bars = ", ".join(f"{y:g}" for y in ladder.bar_positions_m)
    tree.write_text(
        "include: [lib/brachiation.yaml]\n"
        f"ladder: {{bars_m: [{bars}]}}\n"
        f"start: {start}\n"
        "root:\n  forward_brachiation:\n"
        f"    {{controller: {controller}, pause_s: 1.0, gap_plans: '{gap_plans}'}}\n",
        encoding="utf-8",
    )
    return tree


def test_a_missing_gap_plan_names_the_file_and_the_command(tmp_path, capsys):
    plans = tmp_path / "plans"
    shutil.copytree(PLANS, plans)
    ladder = load_mission(TREE).ladder
    behind_m, ahead_m = gaps_by_bar(ladder)[2]
    missing = plans / f"{gap_plan_stem('BF', behind_m, ahead_m)}.hook_2.csv"
    missing.unlink()
    tree = _one_forward_mission(tmp_path, ladder, str(plans), "{fixed_point: B}")
    with pytest.raises(UsageError) as error:
        load_mission(tree)
    text = str(error.value)
    assert str(missing) in text and "bar 2" in text and "hook_2" in text
    bars = ",".join(f"{y:g}" for y in ladder.bar_positions_m)
    assert f"acromonk trajopt BF --ladder {bars} --out {plans}" in text
    assert main(["tree", "validate", str(tree)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(missing) in err


def test_a_swing_across_wide_gaps_lands_with_its_own_plan(tmp_path):
    """The mission's third BR -> BF -> FC, from B on bar 3 with hook_1 (0.45 m gaps behind
    and ahead, 0.11 m wider than the shipped plans'), with TVLQR, the EKF and the scene's
    sensor noise as `acromonk run` flies it."""
    ladder = load_mission(TREE).ladder
    start = "{fixed_point: B, support_bar: 3, support: hook_1}"
    mission = load_mission(_one_forward_mission(tmp_path, ladder, "irregular_ladder", start))
    assert min(abs(g - 0.34) for g in gaps_by_bar(ladder)[3]) >= 0.1
    backend = SimBackend(SimConfig(scene=SceneConfig(ladder=ladder), seed=0))
    estimator = ImuEncoderEkf(RobotModel(damping=True))
    result = Runner(mission, backend, estimator, RobotModel(), max_time_s=20.0).run(seed=0)
    assert result.outcome is Outcome.SUCCESS, result.message
    assert result.final_bar == 4
    assert [(s.behavior, s.recovery, s.caught) for s in result.swings] == [("BF", False, True)]
    assert backend.ground_truth().seated_bar == {Support.HOOK_1: 3, Support.HOOK_2: 4}


@pytest.mark.parametrize("support", list(Support))
def test_the_recovery_onto_the_far_bar_aims_its_elbow_as_the_bf_there(support: Support):
    """paper_ladder's ZF and BF onto bar 4 (0.30 m behind, 0.58 m ahead) end with the elbow
    0.02 rad straighter than the IK pose on the bar, inside the angles that seat the hook
    there (-0.04..0.00 rad, hook_2 -0.05..0.00): at ZF.yaml's +0.015 the recovery's hook
    stopped on top of bar 4 (18 mm above it) and took seat pushes, as the BF's had. Both the
    plan file's last sample and its sidecar's xf, within the plans' RK4 end error (0.01 rad
    hook_1, 0.1 rad in hook_2's rates: its joint angles within 0.01 rad of xf)."""
    pinned = RobotModel().pinned(support)
    on_bar = pinned.inverse_kinematics(np.array([0.58, 0.0]))
    for behavior in ("ZF", "BF"):
        stem = f"{gap_plan_stem(behavior, 0.30, 0.58)}.{support.value}"
        xf = np.asarray(read_sidecar(PAPER_PLANS / f"{stem}.yaml")["config"]["xf"])
        assert xf[1] - on_bar[1] == pytest.approx(-0.02, abs=1e-6), behavior
        end = Trajectory.from_csv(PAPER_PLANS / f"{stem}.csv").x[-1]
        assert abs(end[1] - xf[1]) <= 0.01, behavior


@pytest.mark.parametrize("controller", ["pd", "tvlqr"])
def test_the_swing_onto_the_far_bar_drops_its_hook_into_the_groove(tmp_path, controller):
    """paper_ladder's last BF (hook_1 on bar 3, 0.30 m behind, 0.58 m ahead), as `acromonk
    run` flies it: the hook drops into its groove during the paper's catch, with no seat
    push, and the support stays in its own. The plan's elbow aims inside the angles that
    seat it at 0.58 m (retarget.GAP_ARRIVAL_ELBOW_BY_AHEAD); aimed as at the nearer bars
    (+0.015 rad) the hook stopped on top of the bar, its groove 15.5-16.5 mm above the
    bar's centre, and took two seat pushes in every flight (seeds 0-9, both controllers)."""
    ladder = load_mission(PAPER_TREE).ladder
    start = "{fixed_point: B, support_bar: 3, support: hook_1}"
    mission = load_mission(
        _one_forward_mission(tmp_path, ladder, "paper_ladder", start, controller)
    )
    backend = SimBackend(SimConfig(scene=SceneConfig(ladder=ladder), seed=0))
    estimator = ImuEncoderEkf(RobotModel(damping=True))
    result = Runner(mission, backend, estimator, RobotModel(), max_time_s=20.0).run(seed=0)
    assert result.outcome is Outcome.SUCCESS, result.message
    assert [(s.behavior, s.recovery, s.caught) for s in result.swings] == [("BF", False, True)]
    (catch,) = result.catches
    assert catch.seated and catch.pushes == []
    assert backend.ground_truth().seated_bar == {Support.HOOK_1: 3, Support.HOOK_2: 4}


@pytest.mark.slow
@pytest.mark.parametrize(
    ("controller", "at_least"), [("tvlqr", MIN_WINS["tvlqr"]), ("pd", MIN_WINS["pd"])]
)
def test_irregular_ladder_campaign(tmp_path, controller, at_least, capsys):
    """`acromonk run --tree trees/irregular_ladder.yaml` over seeds 0-9: missions that reach
    bar 5 (docs/trees.md, "Irregular ladders", has the measured counts)."""
    wins = 0
    for seed in range(10):
        report = tmp_path / f"{controller}_{seed}.json"
        args = ["run", "--tree", str(TREE), "--controller", controller, "--seed", str(seed)]
        code = main([*args, "--no-record", "--runs-dir", str(tmp_path), "--json", str(report)])
        data = json.loads(report.read_text(encoding="utf-8"))
        wins += code == 0 and data["bars_advanced"] == 4
    assert wins >= at_least


@pytest.mark.slow
@pytest.mark.parametrize("controller", ["pd", "tvlqr"])
@pytest.mark.parametrize(
    ("tree", "bars"), [(RANGE_TREE, 2), (PAPER_TREE, 3)], ids=["range", "paper"]
)
def test_range_ladder_campaign(tmp_path, controller, tree, bars):
    """`acromonk run --tree trees/range_ladder.yaml` (0.22 -> 0.45, 0.45 -> 0.45 m) and
    `trees/paper_ladder.yaml` (0.22 -> 0.45, 0.45 -> 0.30, 0.30 -> 0.58 m) over seeds 0-9:
    every mission reaches its last bar with every command within the motor's 3.5 N m
    (measured 10/10 each, docs/trees.md)."""
    for seed in range(10):
        report, log = tmp_path / f"{seed}.json", tmp_path / f"{seed}.csv"
        args = ["run", "--tree", str(tree), "--controller", controller, "--seed", str(seed)]
        args += ["--no-record", "--runs-dir", str(tmp_path), "--json", str(report)]
        assert main([*args, "--log", str(log)]) == 0, seed
        assert json.loads(report.read_text(encoding="utf-8"))["bars_advanced"] == bars
        with log.open(encoding="utf-8", newline="") as handle:
            largest = max(abs(float(row["u_cmd_nm"])) for row in csv.DictReader(handle))
        assert largest <= 3.5, (seed, largest)
