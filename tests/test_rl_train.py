"""The training pipeline end to end on a tiny budget: worker processes, a checkpoint and its
numpy export at every evaluation, the curve beside TVLQR, the best copy, the budget in
run.json (needs the [rl] extra: skipped without torch)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("torch", reason="rl train needs the [rl] extra (make rl)")
pytest.importorskip("gymnasium", reason="rl train needs the [rl] extra (make rl)")
sb3 = pytest.importorskip("stable_baselines3", reason="rl train needs the [rl] extra (make rl)")

from acromonk_bt.cli import main  # noqa: E402
from acromonk_bt.control.rl_policy import NumpyPolicy  # noqa: E402
from acromonk_bt.rl.curve import best_row, read_curve  # noqa: E402
from acromonk_bt.rl.env import BFEnvConfig  # noqa: E402
from acromonk_bt.rl.train import TrainConfig, train  # noqa: E402

EPISODE_5_S = BFEnvConfig(episode_s=5.0, landing_reward=300.0, action_repeat=3)


def test_two_workers_train_evaluate_checkpoint_and_export(tmp_path: Path, capsys) -> None:
    run = tmp_path / "run"
    args = ["rl", "train", "--recipe", "landing", "--out", str(run), "--steps", "512"]
    args += ["--seed", "3", "--envs", "2", "--eval-every", "256", "--eval-trials", "1"]
    args += ["--n-steps", "128"]
    assert main(args) == 0
    rows = read_curve(run / "curve.csv")
    assert [r.steps for r in rows] == [0, 256, 512]
    assert all(r.tvlqr_landed == 1 for r in rows)  # TVLQR lands its one trial, every row
    assert all(r.steps_per_s > 0 for r in rows[1:])
    for row in rows:  # every evaluation keeps its checkpoint and its numpy export
        assert (run / row.checkpoint).is_file()
        policy = NumpyPolicy.load((run / row.checkpoint).with_suffix(".npz"))
        assert policy.meta["num_timesteps"] == row.steps and policy.meta["seed"] == 3
    best = best_row(rows)
    assert (run / "best.npz").read_bytes() == (run / best.checkpoint).with_suffix(
        ".npz"
    ).read_bytes()
    meta = json.loads((run / "run.json").read_text(encoding="utf-8"))
    assert meta["env"]["shaping"] == "potential" and meta["env"]["action_repeat"] == 3
    assert meta["budget"]["steps"] == 512 and meta["budget"]["n_envs"] == 2
    # the numpy export is the SB3 actor's mean action
    model = sb3.PPO.load(run / "final.zip", device="cpu")
    final = NumpyPolicy.load(run / "final.npz")
    obs = np.random.default_rng(2).normal(0.0, 1.5, (50, 4)).astype(np.float32)
    expected, _ = model.predict(obs, deterministic=True)
    np.testing.assert_allclose([final.action(o) for o in obs], expected[:, 0], atol=1e-5)


def test_one_seed_one_command_gives_the_same_policy(tmp_path: Path) -> None:
    config = TrainConfig(
        total_timesteps=256, seed=7, n_envs=2, eval_every_steps=256, eval_trials=1, n_steps=64
    )
    for name in ("a", "b"):
        train(config, tmp_path / name)
    a, b = (NumpyPolicy.load(tmp_path / name / "final.npz") for name in ("a", "b"))
    for wa, wb in zip(a.weights, b.weights, strict=True):
        np.testing.assert_array_equal(wa, wb)


def test_bad_checkpoint_is_a_usage_error(tmp_path: Path, capsys) -> None:
    junk = tmp_path / "junk.zip"
    junk.write_text("no zip")
    assert main(["rl", "export", str(junk), "--out", str(tmp_path / "p.npz")]) == 2
    assert "junk.zip" in capsys.readouterr().err
    assert not (tmp_path / "p.npz").exists()


def test_fine_tuning_a_clone_fits_the_critic_first_with_the_actor_frozen(tmp_path: Path) -> None:
    clone_npz = Path("policies/clone_tvlqr_hook_1.npz")
    clone = NumpyPolicy.load(clone_npz)
    # warm-up over the first update (2 envs x 64 steps), the actor free in the second
    config = TrainConfig(
        total_timesteps=256,
        seed=1,
        eval_every_steps=128,
        eval_trials=1,
        n_steps=64,
        value_warmup_steps=128,
        target_kl=0.01,
        fine_tune_std=0.03,
    )
    model = train(config, tmp_path, EPISODE_5_S, actor_from=clone_npz)
    # an evaluation runs as its step is collected: step 256's is before the second update
    warmed = NumpyPolicy.load(tmp_path / "checkpoints" / "step_000000256.npz")
    final = NumpyPolicy.load(tmp_path / "final.npz")
    for w_clone, w_warmed in zip(clone.weights, warmed.weights, strict=True):
        np.testing.assert_allclose(w_warmed, w_clone, atol=1e-6)  # float32 copy of the clone
    assert any(not np.allclose(a, b) for a, b in zip(warmed.weights, final.weights, strict=True))
    assert float(np.exp(model.policy.log_std.detach().numpy()[0])) == pytest.approx(0.03, rel=0.1)
    start = sb3.PPO.load(tmp_path / "checkpoints" / "step_000000000.zip", device="cpu")
    critic_moved = [
        not np.allclose(a.detach().numpy(), b.detach().numpy())
        for a, b in zip(
            start.policy.mlp_extractor.value_net.parameters(),
            model.policy.mlp_extractor.value_net.parameters(),
            strict=True,
        )
    ]
    assert all(critic_moved)


def test_actor_from_a_policy_for_the_other_arm_is_a_usage_error(tmp_path: Path, capsys) -> None:
    args = ["rl", "train", "--recipe", "fine-tune", "--out", str(tmp_path / "run")]
    args += ["--actor-from", "policies/clone_tvlqr_hook_2.npz", "--steps", "64"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "clone_tvlqr_hook_2.npz" in err and "hook_1" in err
