"""Smoke test: a few thousand PPO steps, then the export runs without torch (needs [rl])."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("torch")
pytest.importorskip("gymnasium")
sb3 = pytest.importorskip("stable_baselines3")

from acromonk_bt.cli import main  # noqa: E402
from acromonk_bt.control.rl_policy import NumpyPolicy  # noqa: E402


@pytest.mark.slow
def test_train_a_few_thousand_steps_then_export(tmp_path: Path, capsys) -> None:
    run = tmp_path / "run"
    args = ["rl", "train", "--out", str(run), "--steps", "4096", "--seed", "3"]
    args += ["--eval-every", "2048", "--eval-episodes", "2", "--checkpoint-every", "2048"]
    assert main(args) == 0
    for name in ("final.zip", "best_model.zip", "run.json", "evaluations.npz"):
        assert (run / name).is_file(), name
    assert len(list((run / "checkpoints").glob("ppo_*_steps.zip"))) == 2
    out = tmp_path / "policy.npz"
    assert main(["rl", "export", str(run / "final.zip"), "--out", str(out), "--note", "smoke"]) == 0
    policy = NumpyPolicy.load(out)
    assert policy.meta["num_timesteps"] == 4096 and policy.meta["seed"] == 3
    assert policy.meta["note"] == "smoke" and policy.layer_sizes == (4, 64, 64, 1)
    model = sb3.PPO.load(run / "final.zip", device="cpu")
    obs = np.random.default_rng(2).normal(0.0, 1.5, (100, 4)).astype(np.float32)
    expected, _ = model.predict(obs, deterministic=True)
    np.testing.assert_allclose([policy.action(o) for o in obs], expected[:, 0], atol=1e-5)


def test_bad_checkpoint_is_a_usage_error(tmp_path: Path, capsys) -> None:
    junk = tmp_path / "junk.zip"
    junk.write_text("no zip")
    assert main(["rl", "export", str(junk), "--out", str(tmp_path / "p.npz")]) == 2
    assert "junk.zip" in capsys.readouterr().err
    assert not (tmp_path / "p.npz").exists()
