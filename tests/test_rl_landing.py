"""The shipped RL policies in the contact sim: seeded single-BF landing trials (issue 10
acceptance: >= 90 of 100), hanging from either hook, beside the plan trackers on the same
trials; and the policy flying the shipped missions (`controller: rl`)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from acromonk_bt.cli import main
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import make_controller
from acromonk_bt.control.rl_policy import make_rl_policy
from acromonk_bt.model import Support
from acromonk_bt.resources import resource_path
from acromonk_bt.rl.episode import BFSwing, SwingConfig
from acromonk_bt.rl.landing import landing_trials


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


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured 6 of 10: a landing that unseats the old support hook makes the next "
    "back release jerk the elbow (docs/rl.md)",
)
def test_forward_5x_with_the_policy_completes_in_eight_of_ten_seeds(tmp_path) -> None:
    wins = 0
    for seed in range(10):
        report = tmp_path / f"rl_{seed}.json"
        args = ["run", "--controller", "rl", "--seed", str(seed), "--no-record"]
        args += ["--json", str(report)]
        code = main(args)
        data = json.loads(report.read_text(encoding="utf-8"))
        wins += code == 0 and data["bars_advanced"] == 5
    assert wins >= 8
