"""PPO on ``AcroMonkBF-v0`` with Stable-Baselines3's defaults (as the paper), seeded, on one
CPU thread, with progress lines, periodic deterministic evaluation and checkpoints."""

from __future__ import annotations

import json
import logging
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import (
    BaseCallback,
    CallbackList,
    CheckpointCallback,
    EvalCallback,
)
from stable_baselines3.common.monitor import Monitor

from acromonk_bt.errors import UsageError
from acromonk_bt.rl.env import AcroMonkBFEnv, BFEnvConfig

log = logging.getLogger(__name__)

BEST_MODEL = "best_model.zip"  # EvalCallback's name for the best evaluated policy
EVAL_SEED_OFFSET = 10_000  # evaluation episodes never share seeds with training ones


@dataclass(frozen=True)
class TrainConfig:
    """One training run; everything else is SB3's PPO default."""

    total_timesteps: int = 2_000_000
    seed: int = 0
    eval_every_steps: int = 20_000
    eval_episodes: int = 20
    checkpoint_every_steps: int = 50_000
    progress_every_steps: int = 10_000

    def __post_init__(self) -> None:
        for name in ("total_timesteps", "eval_every_steps", "eval_episodes"):
            if getattr(self, name) < 1:
                raise UsageError("rl train", f"{name} = {getattr(self, name)}", "use >= 1")
        if self.checkpoint_every_steps < 1 or self.progress_every_steps < 1:
            raise UsageError("rl train", "checkpoint and progress intervals must be >= 1")


class _Progress(BaseCallback):
    """Logs steps, rate and the recent episodes' return, length and success rate."""

    def __init__(self, every_steps: int) -> None:
        super().__init__()
        self.every_steps = every_steps
        self._t0 = time.perf_counter()
        self._start_steps = 0
        self._returns: list[float] = []
        self._lengths: list[int] = []
        self._successes: list[bool] = []

    def _on_training_start(self) -> None:
        self._t0 = time.perf_counter()
        self._start_steps = self.num_timesteps  # > 0 when resuming

    def _on_step(self) -> bool:
        for info, done in zip(self.locals["infos"], self.locals["dones"], strict=True):
            if done and "episode" in info:
                self._returns.append(float(info["episode"]["r"]))
                self._lengths.append(int(info["episode"]["l"]))
                self._successes.append(bool(info.get("is_success", False)))
        if self.num_timesteps % self.every_steps == 0 and self._returns:
            rate = (self.num_timesteps - self._start_steps) / (time.perf_counter() - self._t0)
            log.info(
                "steps %d (%.0f/s): %d episodes, return %.1f, length %.0f, success %.2f",
                self.num_timesteps,
                rate,
                len(self._returns),
                np.mean(self._returns),
                np.mean(self._lengths),
                np.mean(self._successes),
            )
            self._returns, self._lengths, self._successes = [], [], []
        return True


def train(
    config: TrainConfig,
    out_dir: Path,
    env_config: BFEnvConfig | None = None,
    resume: Path | None = None,
) -> PPO:
    """Train (or continue ``resume``) and save ``final.zip``, ``best_model.zip``,
    ``checkpoints/`` and ``run.json`` (the configuration) under ``out_dir``."""
    torch.set_num_threads(1)
    out_dir.mkdir(parents=True, exist_ok=True)
    env_config = env_config if env_config is not None else BFEnvConfig()
    env = Monitor(AcroMonkBFEnv(env_config), info_keywords=("is_success",))
    eval_env = Monitor(AcroMonkBFEnv(env_config))
    env.reset(seed=config.seed)
    eval_env.reset(seed=config.seed + EVAL_SEED_OFFSET)
    if resume is not None:
        if not resume.is_file():
            raise UsageError(str(resume), "no such checkpoint", "give a .zip saved by rl train")
        model = PPO.load(resume, env=env, device="cpu")
    else:
        model = PPO("MlpPolicy", env, seed=config.seed, device="cpu")
    run = {
        "train": asdict(config),
        "env": asdict(env_config),
        "resumed_from": str(resume) if resume else None,
    }
    (out_dir / "run.json").write_text(json.dumps(run, indent=2, default=str))
    callbacks = CallbackList(
        [
            _Progress(config.progress_every_steps),
            CheckpointCallback(config.checkpoint_every_steps, str(out_dir / "checkpoints"), "ppo"),
            EvalCallback(
                eval_env,
                n_eval_episodes=config.eval_episodes,
                eval_freq=config.eval_every_steps,
                best_model_save_path=str(out_dir),
                log_path=str(out_dir),
                deterministic=True,
                verbose=1,
            ),
        ]
    )
    model.learn(config.total_timesteps, callback=callbacks, reset_num_timesteps=resume is None)
    model.save(out_dir / "final.zip")
    return model
