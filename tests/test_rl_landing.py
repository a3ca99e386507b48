"""The RL policies in the contact sim: the TVLQR clones (the baseline) in seeded single-BF
landing trials, hanging from either hook, beside the plan trackers on the same trials; the
shipped PPO policy against the issue's targets; the policy flying the shipped missions
(`controller: rl`)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from acromonk_bt.backend import InitialCondition
from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.cli import main
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import make_controller
from acromonk_bt.control.rl_policy import NumpyPolicy, make_rl_policy, shipped_policy
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.resources import resource_path
from acromonk_bt.rl.episode import BFSwing, SwingConfig
from acromonk_bt.rl.landing import landing_trials
from acromonk_bt.runner import Outcome, Runner
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig


def _clone(support: Support) -> Path:
    return resource_path("policies", f"clone_tvlqr_{support.value}.npz")


def _trials(support: Support, seeds: range, start_noise_scale: float = 0.0, path=None):
    swing = BFSwing(SwingConfig(support=support, start_noise_scale=start_noise_scale))
    policy = make_rl_policy(support, path=path)  # 80 Hz, as the robot runs it
    return landing_trials(policy, swing, seeds, max_swing_s=policy.horizon_s)


@pytest.mark.parametrize("support", [Support.HOOK_1, Support.HOOK_2])
def test_the_clone_baseline_lands_the_first_seeded_trials(support: Support) -> None:
    results = _trials(support, range(5), path=_clone(support))
    assert sum(r.landed for r in results) >= 4
    # the policy flies the energy-weighted one-pump plan it was cloned from (1.874 / 1.880
    # s, q_F just after its end) with about TVLQR's elbow work on it (1.52 / 1.62 J;
    # measured 1.41-1.44 and 1.62-1.66 J, 1.86-1.91 s; docs/rl.md): within 15 % of it, and
    # under the 1.93 / 1.91 s plans' 2.1-2.3 J before the energy weighting
    energy = np.mean([r.energy_j for r in results if r.landed])
    assert 1.3 < energy < 1.85
    assert all(1.7 < r.swing_s < 2.3 for r in results if r.landed)


def test_plan_trackers_fly_the_same_trials_given_their_plan() -> None:
    swing = BFSwing(SwingConfig(start_noise_scale=0.0))
    robot = swing.backend.scene.robot
    tvlqr = make_controller("tvlqr", robot, Support.HOOK_1)
    plan = load_plan("BF", Support.HOOK_1)
    results = landing_trials(tvlqr, swing, range(3), max_swing_s=5.0, plan=plan)
    assert all(r.landed for r in results)
    # q_F is reached just after the plan's end (its xf is 0.06 rad past q_F, coming down)
    assert all(plan.duration_s - 0.2 < r.swing_s < plan.duration_s + 0.3 for r in results)


@pytest.mark.slow
@pytest.mark.parametrize("support", [Support.HOOK_1, Support.HOOK_2])
def test_the_clone_baseline_lands_the_swing_hook_on_the_front_bar(support: Support) -> None:
    """The baseline on the issue's 100 trials (sigma_BR0 start noise): measured 92 (hook_1)
    and 90 (hook_2) of 100 (docs/rl.md); bounds 4 under, the spread of a one-pump swing's
    landing between seeds of the same clone round (its 50-trial checks moved by 0.1)."""
    results = _trials(support, range(100), start_noise_scale=1.0, path=_clone(support))
    landed = sum(r.landed for r in results)
    print(f"{support.value}: {landed}/100 landed")
    assert landed >= {Support.HOOK_1: 88, Support.HOOK_2: 86}[support]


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
start: {{x: [{q1}, {q2}, 0.0, 0.0], support_bar: 2, support: {support}}}
root: {{sequence: {{memory: true, children: [
  {{idle: {{duration_s: 1.0}}}},{catch}
  {{idle: {{duration_s: 0.5}}}}]}}}}
"""
# the catch's seat phase alone (no paper push): the re-seat forward_5x's reseat_s step did
SEAT_PHASE = "\n  {catch: {kind: FC, bar: behind, idle_s: 0.0, duration_s: 0.0}},"
# Behind the bar by more than the groove captures at rest (dropped from 6 mm behind,
# hook_2 still slides in; from 8 mm both hooks come to rest beside the groove).
BESIDE_GROOVE_M = 0.008


def _beside_the_groove(support: Support) -> tuple[float, float]:
    """Elbow and support angles that put the old support hook ``BESIDE_GROOVE_M`` behind bar
    1, just clear of it (hanging from ``support`` on bar 2), as a policy landing can leave
    it; at rest, it then drops onto the bar beside its groove."""
    backend = SimBackend(SimConfig(scene=SceneConfig(ladder=Ladder.uniform(4, 0.34))))
    ladder, pinned = backend.scene.ladder, backend.scene.robot.pinned(support)
    for lift_mm in range(20):
        offset = np.array([-BESIDE_GROOVE_M, 1e-3 * lift_mm])
        q = pinned.inverse_kinematics(ladder.bar_yz(1) + offset - ladder.bar_yz(2))
        x = (float(q[0]), float(q[1]), 0.0, 0.0)
        backend.reset(InitialCondition(fixed_point=None, support_bar=2, support=support, x=x))
        if all(backend.data.contact[i].dist > 0.0 for i in range(backend.data.ncon)):
            return x[0], x[1]
    pytest.fail("no collision-free start beside the groove")


@pytest.mark.parametrize("support", [Support.HOOK_1, Support.HOOK_2])
def test_the_catch_s_seat_phase_reseats_the_old_support_hook_after_a_landing(
    tmp_path, support: Support
) -> None:
    """The catch's seat phase (which replaced forward_5x's re-seat step, -1.5 N m for 0.5 s
    after the support switch), flown as `acromonk run` flies it (EKF, the scene's sensor
    noise), from a landing that left the old support hook resting on its bar beside the
    groove, the elbow open: the seat test sees it from the estimate, a push slides the hook
    back in and closes the elbow onto B; without a catch, the hook stays out."""
    q1, q2 = _beside_the_groove(support)
    q_b_rad = RobotModel().pinned(support).inverse_kinematics(np.array([-0.34, 0.0]))
    for catch in ("", SEAT_PHASE):
        path = tmp_path / f"reseat_{bool(catch)}.yaml"
        text = RESEAT_MISSION.format(q1=q1, q2=q2, support=support.value, catch=catch)
        path.write_text(text)
        mission = load_mission(path)
        backend = SimBackend(SimConfig(scene=SceneConfig(ladder=mission.ladder), seed=1))
        estimator = ImuEncoderEkf(RobotModel(damping=True))
        result = Runner(mission, backend, estimator, RobotModel()).run(seed=1)
        assert result.outcome is Outcome.SUCCESS, result.message
        truth = backend.ground_truth()
        assert truth.seated_bar[support] == 2  # the support never moved
        old_offset_m = np.linalg.norm(
            truth.groove_yz_m[support.other] - backend.scene.ladder.bar_yz(1)
        )
        gap_rad = abs(backend.pinned_state(support)[1] - q_b_rad[1])
        print(
            f"{support.value} catch {bool(catch)}: old hook {1e3 * old_offset_m:.1f} mm off, "
            f"elbow {1e3 * gap_rad:.1f} mrad from B"
        )
        if not catch:
            # resting on the bar 5-8 mm behind the groove centre: the elbow 0.02-0.03 rad open
            assert truth.seated_bar[support.other] is None, old_offset_m
            assert old_offset_m > 0.004 and gap_rad > 0.015, (old_offset_m, gap_rad)
        else:
            # seated: groove on the bar within its 0.5 mm clearance plus contact (1.5 mm), the
            # elbow at B's angle within what that 1.5 mm allows over the 0.34 m span (5 mrad)
            assert truth.seated_bar[support.other] == 1
            assert old_offset_m < 0.0015 and gap_rad < 0.005, (old_offset_m, gap_rad)
            (record,) = result.catches  # it pushed: the hook read as out of its groove
            assert record.seated and len(record.pushes) >= 1


@pytest.mark.slow
def test_forward_5x_with_the_policy_completes_in_nine_of_ten_seeds(tmp_path) -> None:
    """The issue's target: 9 of 10 seeds (the robot managed 1 of 10), forward_5x as shipped
    (no rest before BR). Measured with the shipped pair (the fifth session's fine-tunes),
    seeds 0-9: 10 of 10 without a recovery (docs/rl.md); the pair before them flew 9."""
    wins = 0
    for seed in range(10):
        report = tmp_path / f"rl_{seed}.json"
        args = ["run", "--controller", "rl", "--seed", str(seed)]
        args += ["--no-record", "--json", str(report)]
        code = main(args)
        data = json.loads(report.read_text(encoding="utf-8"))
        wins += code == 0 and data["bars_advanced"] == 5
    assert wins >= 9


@pytest.mark.parametrize("support", [Support.HOOK_1, Support.HOOK_2])
def test_the_shipped_policy_is_ppo_trained_not_a_clone(support: Support) -> None:
    """Issue 18: the RL controller is a policy PPO trained, not TVLQR cloned into the net.
    It is a clone fine-tuned by PPO (docs/rl.md): its steps go past the value warm-up
    (the actor frozen), its weights are not the shipped clone's, and its reward charges the
    work. Both descend from the shipped clones of the energy-weighted plans (3 s episodes,
    two fine-tunes in a row) and were paid the landing only with the support still seated."""
    policy = NumpyPolicy.load(shipped_policy(support))
    clone = NumpyPolicy.load(_clone(support))
    assert policy.meta["num_timesteps"] > 32_768 and "PPO fine-tune" in policy.meta["note"]
    assert any(not np.allclose(a, b) for a, b in zip(policy.weights, clone.weights, strict=True))
    assert policy.meta["reward"]["shaping"] == "potential"  # --recipe fine-tune
    assert policy.meta["reward"]["energy_weight_per_j"] == 30.0
    assert policy.meta["episode_s"] == 3.0
    assert policy.meta["reward"]["landing_needs_seated_support"] is True


def _issue_trials(support: Support):
    """The issue's 100 trials: seeds 0-99, sigma_BR0 start noise, observation noise 0.025,
    the shipped policy at 80 Hz, TVLQR on the same trials."""
    swing = BFSwing(SwingConfig(support=support, start_noise_scale=1.0))
    tvlqr = make_controller("tvlqr", swing.backend.scene.robot, support)
    plan = load_plan("BF", support)
    tracker = landing_trials(tvlqr, swing, range(100), max_swing_s=5.0, plan=plan)
    return _trials(support, range(100), start_noise_scale=1.0), tracker


@pytest.fixture(scope="module")
def shipped_hook_1_trials():
    return _issue_trials(Support.HOOK_1)


@pytest.fixture(scope="module")
def shipped_hook_2_trials():
    return _issue_trials(Support.HOOK_2)


def _landed_energy_j(results) -> float:
    return float(np.mean([r.energy_j for r in results if r.landed]))


@pytest.mark.slow
def test_the_shipped_policy_lands_as_measured(shipped_hook_1_trials) -> None:
    """docs/rl.md: 100 of 100 (the policy it was fine-tuned from 92, its clone 92) at 1.587 J
    of elbow work per landing, a 1.91 s swing; TVLQR on the same energy-weighted 1.874 s plan
    lands all 100 at 1.522 J. The issue's target, >= 97 (seeds 0-99, sigma_BR0 start noise,
    observation noise 0.025), is met and is the bound: 3 under the measured count, as the
    run's 100-trial validation curve moved between its best checkpoints (95-97)."""
    policy = shipped_hook_1_trials[0]
    assert sum(r.landed for r in policy) >= 97
    assert _landed_energy_j(policy) < 1.62  # measured 1.587 J; ~2 % over it
    assert all(1.7 < r.swing_s <= 2.0 for r in policy if r.landed)  # one pump, the robot's


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="measured 1.04 x TVLQR's work (docs/rl.md)")
def test_the_shipped_policy_reaches_the_issues_energy_target(shipped_hook_1_trials) -> None:
    """Issue 18: <= 0.8 x TVLQR's elbow work per landed swing."""
    policy, tvlqr = shipped_hook_1_trials
    assert _landed_energy_j(policy) <= 0.8 * _landed_energy_j(tvlqr)


@pytest.mark.slow
def test_the_shipped_hook_2_policy_lands_as_measured(shipped_hook_2_trials) -> None:
    """docs/rl.md: 96 of 100 (the policy it was fine-tuned from 95, its clone 90) at 1.597 J
    of elbow work per landing, a 1.89 s swing; TVLQR on the same energy-weighted 1.880 s
    plan lands 96 at 1.615 J. Bounds a few trials under it: the run's 100-trial validation
    curve moved between 88 and 95."""
    policy = shipped_hook_2_trials[0]
    assert sum(r.landed for r in policy) >= 93
    assert _landed_energy_j(policy) < 1.63  # measured 1.597 J; ~2 % over it
    assert all(1.7 < r.swing_s <= 2.0 for r in policy if r.landed)  # one pump, the robot's


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="measured 96 of 100, 0.99 x TVLQR's work (docs/rl.md)")
def test_the_shipped_hook_2_policy_reaches_the_landing_and_energy_targets(
    shipped_hook_2_trials,
) -> None:
    """Issue 18: >= 97 of 100 and <= 0.8 x TVLQR's elbow work per landed swing."""
    policy, tvlqr = shipped_hook_2_trials
    assert sum(r.landed for r in policy) >= 97
    assert _landed_energy_j(policy) <= 0.8 * _landed_energy_j(tvlqr)
