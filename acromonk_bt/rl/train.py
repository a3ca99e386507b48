"""PPO on ``AcroMonkBF-v0`` with Stable-Baselines3's defaults (as the paper), seeded, on one
CPU thread, with progress lines, periodic deterministic evaluation and checkpoints.

With a warm start (``acromonk_bt.rl.clone``) the actor first clones a plan tracker, and the
PPO that follows fine-tunes it: a smaller action spread, learning rate and clip range (so
the first updates do not undo the clone), and a ground-truth landing check (numpy policy,
``landing_trials``) that keeps the checkpoint landing most often, then with the least
elbow work, as ``best_landing.zip``.
"""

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

from acromonk_bt.atomic import atomic_write
from acromonk_bt.control.rl_policy import RLPolicy
from acromonk_bt.errors import UsageError, require_at_least
from acromonk_bt.rl.clone import CloneConfig, warm_start
from acromonk_bt.rl.env import AcroMonkBFEnv, BFEnvConfig
from acromonk_bt.rl.episode import BFSwing
from acromonk_bt.rl.export import policy_from_model
from acromonk_bt.rl.landing import landing_trials

log = logging.getLogger(__name__)

BEST_MODEL = "best_model.zip"  # EvalCallback's name for the best evaluated policy
BEST_LANDING = "best_landing.zip"  # the checkpoint that landed most often (warm starts)
WARM_START = "warm_start.zip"  # the clone, before any PPO update
EVAL_SEED_OFFSET = 10_000  # evaluation episodes never share seeds with training ones
LANDING_SEED_OFFSET = 30_000  # the landing checks' seeds, apart from both


@dataclass(frozen=True)
class TrainConfig:
    """One training run; everything else is SB3's PPO default."""

    total_timesteps: int = 2_000_000  # PPO steps; 0 with a warm start: the clone alone
    seed: int = 0
    eval_every_steps: int = 20_000
    eval_episodes: int = 20
    checkpoint_every_steps: int = 50_000
    progress_every_steps: int = 10_000
    # fine-tuning a warm start (SB3's defaults: std 1, i.e. 3 N m of exploration noise,
    # learning rate 3e-4, clip 0.2)
    fine_tune_std: float = 0.1
    fine_tune_learning_rate: float = 3e-5
    fine_tune_clip_range: float = 0.05
    landing_every_steps: int = 50_000
    landing_trials: int = 50

    def __post_init__(self) -> None:
        require_at_least("rl train", self, ("total_timesteps",), minimum=0)
        require_at_least(
            "rl train", self, ("eval_every_steps", "eval_episodes", "landing_every_steps")
        )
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


class _Landing(BaseCallback):
    """Every ``every_steps``: the deterministic policy (numpy, 80 Hz, as ``RLPolicy`` runs
    it) in ``trials`` seeded landing trials; saves the best as ``best_landing.zip``."""

    def __init__(self, env_config: BFEnvConfig, out_dir: Path, every_steps: int, trials: int):
        super().__init__()
        self.env_config, self.out_dir = env_config, out_dir
        self.every_steps, self.trials = every_steps, trials
        self.swing = BFSwing(env_config.swing)
        self.best: tuple[float, float] | None = None
        self.history: list[dict] = []

    def check(self) -> None:
        policy = RLPolicy(policy_from_model(self.model, self.env_config))
        seeds = range(LANDING_SEED_OFFSET, LANDING_SEED_OFFSET + self.trials)
        results = landing_trials(
            policy, self.swing, seeds, self.env_config.obs_noise_std, self.env_config.episode_s
        )
        landed = sum(r.landed for r in results) / len(results)
        energy_j = float(np.mean([r.energy_j for r in results]))
        self.history.append({"steps": self.num_timesteps, "landed": landed, "energy_j": energy_j})
        log.info("steps %d: lands %.2f (%.2f J)", self.num_timesteps, landed, energy_j)
        if self.best is None or (landed, -energy_j) > self.best:
            self.best = (landed, -energy_j)
            self.model.save(self.out_dir / BEST_LANDING)
        _write_json(self.out_dir / "landing.json", self.history)

    def _on_training_start(self) -> None:
        self.check()

    def _on_step(self) -> bool:
        if self.num_timesteps % self.every_steps == 0:
            self.check()
        return True

    def _on_training_end(self) -> None:
        if self.history[-1]["steps"] != self.num_timesteps:
            self.check()


def _write_json(path: Path, data: object) -> None:
    with atomic_write(path) as handle:
        json.dump(data, handle, indent=2, default=str)


def _fine_tune_settings(model: PPO, config: TrainConfig) -> None:
    """Small exploration, learning rate and clip range around a cloned actor."""
    with torch.no_grad():
        model.policy.log_std.fill_(float(np.log(config.fine_tune_std)))
    model.learning_rate = config.fine_tune_learning_rate
    model.lr_schedule = lambda _progress: config.fine_tune_learning_rate
    model.clip_range = lambda _progress: config.fine_tune_clip_range


def train(
    config: TrainConfig,
    out_dir: Path,
    env_config: BFEnvConfig | None = None,
    resume: Path | None = None,
    clone: CloneConfig | None = None,
    fine_tune: bool = False,
) -> PPO:
    """Train (or continue ``resume``, or first clone ``clone.expert``) and save
    ``final.zip``, ``best_model.zip``, ``checkpoints/`` and ``run.json`` (the
    configuration) under ``out_dir``; with ``clone`` also ``warm_start.zip``; with
    ``clone`` or ``fine_tune`` (``resume`` is a clone) ``best_landing.zip`` and
    ``landing.json``."""
    if config.total_timesteps == 0 and clone is None:
        raise UsageError("rl train", "--steps 0", "only with --warm-start (the clone alone)")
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
        model.set_random_seed(config.seed)
    else:
        model = PPO("MlpPolicy", env, seed=config.seed, device="cpu")
    run = {
        "train": asdict(config),
        "env": asdict(env_config),
        "resumed_from": str(resume) if resume else None,
        "warm_start": asdict(clone) if clone else None,
        "fine_tune": fine_tune,
    }
    _write_json(out_dir / "run.json", run)
    extra: list[BaseCallback] = []
    if clone is not None:
        start = time.perf_counter()
        run["clone_rounds"] = warm_start(model, env_config, clone)
        run["clone_s"] = time.perf_counter() - start
        _write_json(out_dir / "run.json", run)
        model.save(out_dir / WARM_START)
        if config.total_timesteps == 0:  # the clone alone
            model.save(out_dir / "final.zip")
            return model
    if clone is not None or fine_tune:
        _fine_tune_settings(model, config)
        extra.append(
            _Landing(env_config, out_dir, config.landing_every_steps, config.landing_trials)
        )
    callbacks = CallbackList(
        [
            *extra,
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
