"""The warm start: expert data (DART), the DAgger gate on the plan, the fit (needs [rl])."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("torch")
pytest.importorskip("gymnasium")
sb3 = pytest.importorskip("stable_baselines3")

from acromonk_bt.cli import main  # noqa: E402
from acromonk_bt.control.rl_policy import NumpyPolicy, RLPolicy  # noqa: E402
from acromonk_bt.rl.clone import CloneConfig, collect, expert_for, fit  # noqa: E402
from acromonk_bt.rl.env import AcroMonkBFEnv, BFEnvConfig  # noqa: E402
from acromonk_bt.rl.episode import BFSwing  # noqa: E402
from acromonk_bt.rl.export import policy_from_model  # noqa: E402

ENV = BFEnvConfig(episode_s=5.0)


@pytest.fixture(scope="module")
def swing() -> BFSwing:
    return BFSwing(ENV.swing)


def test_unperturbed_expert_data_reaches_q_f_and_labels_in_torque_limit_units(swing):
    config = CloneConfig(perturbation_nm=0.0, rates_hz=(250.0,))
    expert, plan = expert_for(swing, config)
    obs, labels, reached = collect(
        swing, expert, plan, None, 2, ENV, config, np.random.default_rng(0)
    )
    assert reached == 1.0  # TVLQR on its plan gets the hook to q_F from the release
    # each episode ends at q_F, just after the plan's end (1.874 s; its xf is past q_F, coming
    # down): as the landing trials measure, within -0.2..+0.3 s of it
    ticks = 2 * 250 * plan.duration_s
    assert ticks - 2 * 250 * 0.2 < len(obs) < ticks + 2 * 250 * 0.3 and obs.shape[1] == 4
    assert np.abs(labels).max() <= 1.0
    # the observation is the state plus noise: the angles start near the plan's (its x0 is
    # the release state, sigma_BR0 0.03 rad)
    assert np.abs(obs[0, :2] - plan.x0[:2]).max() < 0.15


def test_dagger_episodes_end_once_the_clone_leaves_the_plan(swing):
    """A learner that does nothing swings passively: far from the plan within a second."""
    config = CloneConfig(rates_hz=(80.0,))
    expert, plan = expert_for(swing, config)
    model = sb3.PPO("MlpPolicy", AcroMonkBFEnv(ENV), seed=0, device="cpu")
    trained = policy_from_model(model, ENV)
    weights = (*trained.weights[:-1], np.zeros_like(trained.weights[-1]))
    biases = (*trained.biases[:-1], np.zeros_like(trained.biases[-1]))
    idle = RLPolicy(NumpyPolicy(weights, biases, trained.activation, trained.meta), 80.0)
    obs, _labels, reached = collect(
        swing, expert, plan, idle, 1, ENV, config, np.random.default_rng(1)
    )
    assert reached == 0.0 and len(obs) < 250  # < 1 s of the 1.874 s plan


def test_fit_regresses_the_actor_on_the_labels():
    model = sb3.PPO("MlpPolicy", AcroMonkBFEnv(ENV), seed=0, device="cpu")
    rng = np.random.default_rng(2)
    obs = rng.normal(0.0, 1.0, (4000, 4)).astype(np.float32)
    labels = np.tanh(obs @ np.array([0.5, -0.3, 0.2, 0.1]))
    config = CloneConfig(epochs_per_round=20)
    loss = fit(model, obs, labels, config, seed=0)
    assert loss < 1e-3  # the labels' variance is ~0.1
    policy = policy_from_model(model, ENV)
    predicted = np.array([policy.action(o) for o in obs[:200]])
    assert np.abs(predicted - labels[:200]).max() < 0.1


def test_config_rejects_unknown_experts():
    with pytest.raises(Exception, match="one of tvlqr, pd"):
        replace(CloneConfig(), expert="lqr")


@pytest.mark.slow
def test_warm_start_command_writes_a_policy_that_exports(tmp_path: Path):
    run = tmp_path / "run"
    args = ["rl", "train", "--warm-start", "tvlqr", "--steps", "0", "--out", str(run)]
    args += ["--expert-episodes", "3", "--clone-rounds", "1", "--dagger-episodes", "2"]
    assert main(args) == 0
    for name in ("final.zip", "warm_start.zip", "run.json"):
        assert (run / name).is_file(), name
    out = tmp_path / "p.npz"
    assert main(["rl", "export", str(run / "final.zip"), "--out", str(out)]) == 0
    policy = NumpyPolicy.load(out)
    # the export takes the episode length and the support from the run's run.json (the
    # warm start's default: 3 s, the 1.9 s plan and its hold)
    assert policy.meta["episode_s"] == 3.0 and RLPolicy(policy).horizon_s == 3.0
    assert policy.meta["support"] == "hook_1"
