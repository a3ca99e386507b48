"""The shipped RL policies in the contact sim: seeded single-BF landing trials (issue 10
acceptance: >= 90 of 100), hanging from either hook, beside the plan trackers on the same
trials; and the policy flying the shipped missions (`controller: rl`)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.cli import main
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import make_controller
from acromonk_bt.control.rl_policy import make_rl_policy
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.resources import resource_path
from acromonk_bt.rl.episode import BFSwing, SwingConfig
from acromonk_bt.rl.landing import landing_trials
from acromonk_bt.runner import Outcome, Runner
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig


def _trials(support: Support, seeds: range, start_noise_scale: float = 0.0):
    swing = BFSwing(SwingConfig(support=support, start_noise_scale=start_noise_scale))
    policy = make_rl_policy(support)  # 80 Hz, as the robot runs it
    return landing_trials(policy, swing, seeds, max_swing_s=policy.horizon_s)


@pytest.mark.parametrize("support", [Support.HOOK_1, Support.HOOK_2])
def test_shipped_policy_lands_the_first_seeded_trials(support: Support) -> None:
    results = _trials(support, range(5))
    assert sum(r.landed for r in results) >= 4
    # the policy pumps like the tracker's plan (4.4 s; hook_2's clone flips up one swing
    # early, at 3.2 s) with about the tracker's elbow work, 2.9-3.3 J (docs/rl.md)
    energy = np.mean([r.energy_j for r in results if r.landed])
    assert 2.5 < energy < 3.6
    assert all(3.0 < r.swing_s < 5.0 for r in results if r.landed)


def test_plan_trackers_fly_the_same_trials_given_their_plan() -> None:
    swing = BFSwing(SwingConfig(start_noise_scale=0.0))
    robot = swing.backend.scene.robot
    tvlqr = make_controller("tvlqr", robot, Support.HOOK_1)
    plan = load_plan("BF", Support.HOOK_1)
    results = landing_trials(tvlqr, swing, range(3), max_swing_s=5.0, plan=plan)
    assert all(r.landed for r in results)
    # q_F is reached just after the plan's end (its xf is 0.08 rad past q_F, coming down)
    assert all(plan.duration_s - 0.2 < r.swing_s < plan.duration_s + 0.3 for r in results)


@pytest.mark.slow
@pytest.mark.parametrize("support", [Support.HOOK_1, Support.HOOK_2])
def test_shipped_policy_lands_the_swing_hook_on_the_front_bar(support: Support) -> None:
    results = _trials(support, range(100))
    landed = sum(r.landed for r in results)
    print(f"{support.value}: {landed}/100 landed")
    assert landed >= 90


def test_single_bf_mission_with_the_policy(tmp_path) -> None:
    """One BR -> BF -> FC -> switch as `acromonk run` flies it (EKF, 300 Hz ticks, the
    policy at 80 Hz): the policy's swing ends at q_F and the catch seats the hook."""
    report = tmp_path / "report.json"
    tree = str(resource_path("trees", "single_bf.yaml"))
    args = ["run", "--tree", tree, "--controller", "rl", "--no-record", "--json", str(report)]
    assert main(args) == 0
    data = json.loads(report.read_text(encoding="utf-8"))
    assert data["bars_advanced"] == 1 and data["recoveries"] == 0


RESEAT_MISSION = """version: 1
ladder: {{n_bars: 4, spacing_m: 0.34}}
start: {{fixed_point: B, support_bar: 1, support: {support}}}
root: {{sequence: {{memory: true, children: [
  {{idle: {{duration_s: 1.0}}}}, {{release: {{kind: BR}}}},
  {{swing: {{behavior: BF, controller: rl, hold_s: 0.4}}}}, {{catch: {{kind: FC}}}},
  {{at_fixed_point: {{point: F}}}}, {{switch_support: {{to: F}}}},
  {{catch: {{kind: FC, idle_s: 0.0, duration_s: {reseat_s}, torque_nm: 1.5}}}},
  {{idle: {{duration_s: 0.5}}}}]}}}}
"""


@pytest.mark.parametrize(("support", "seed"), [(Support.HOOK_1, 1), (Support.HOOK_2, 10)])
def test_closing_the_elbow_reseats_the_old_support_hook_after_a_landing(
    tmp_path, support: Support, seed: int
) -> None:
    """One BF flown by the policy as `acromonk run` flies it (EKF, the scene's sensor
    noise): on these seeds the landing leaves the old support hook beside its groove
    (ground truth), the elbow 0.03 rad short of B's angle; forward_5x's re-seat step
    (-1.5 N m for reseat_s after the support switch) slides it back in."""
    seated = {}
    for reseat_s in (0.0, 0.5):
        path = tmp_path / f"reseat_{reseat_s}.yaml"
        path.write_text(RESEAT_MISSION.format(support=support.value, reseat_s=reseat_s))
        mission = load_mission(path)
        backend = SimBackend(SimConfig(scene=SceneConfig(ladder=mission.ladder), seed=seed))
        estimator = ImuEncoderEkf(RobotModel(damping=True))
        result = Runner(mission, backend, estimator, RobotModel()).run(seed=seed)
        assert result.outcome is Outcome.SUCCESS, result.message
        truth = backend.ground_truth()
        assert truth.seated_bar[support.other] == 2  # the new support, on the bar ahead
        seated[reseat_s] = truth.seated_bar[support]
        q_b_rad = RobotModel().pinned(support.other).inverse_kinematics(np.array([-0.34, 0.0]))
        gap_rad = abs(truth.x[1] - q_b_rad[1])
        assert (gap_rad > 0.02) if reseat_s == 0.0 else (gap_rad < 0.005), (reseat_s, truth.x)
    assert seated == {0.0: None, 0.5: 1}


@pytest.mark.slow
def test_forward_5x_with_the_policy_completes_in_nine_of_ten_seeds(tmp_path) -> None:
    """Measured 9 of 10 (seed 2 misses; 6 of 10 without forward_5x's re-seat step, docs/rl.md)."""
    wins = 0
    for seed in range(10):
        report = tmp_path / f"rl_{seed}.json"
        args = ["run", "--controller", "rl", "--seed", str(seed), "--no-record"]
        args += ["--json", str(report)]
        code = main(args)
        data = json.loads(report.read_text(encoding="utf-8"))
        wins += code == 0 and data["bars_advanced"] == 5
    assert wins >= 9
