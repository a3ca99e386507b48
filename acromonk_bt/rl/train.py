"""PPO on ``AcroMonkBF-v0`` (Stable-Baselines3), over ``n_envs`` worker processes, seeded.

At every evaluation the policy is saved (``checkpoints/step_<N>.zip`` and its numpy export
``.npz``) and flown as ``RLPolicy`` runs it (numpy, 80 Hz) in fixed seeded landing trials,
beside TVLQR on the same trials; one row per evaluation goes to ``curve.csv``
(``acromonk_bt.rl.curve``) and the best (most landings, then least elbow work) is copied to
``best.zip`` / ``best.npz``. Everything a run needs is in its ``run.json``; SB3's own
per-update metrics (KL, explained variance, clip fraction, std) go to ``progress.csv``.

With a warm start (``acromonk_bt.rl.clone``, or an exported policy such as a shipped clone)
the PPO that follows fine-tunes the actor: a smaller action spread, learning rate and clip
range, a KL stop, and first a value warm-up (the critic fitted on the warm start's own
rollouts with the actor frozen: an untrained critic's advantages made an earlier fine-tune
collapse, docs/rl.md).
"""

from __future__ import annotations

import json
import logging
import platform
import shutil
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import gymnasium
import numpy as np
import stable_baselines3
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import BaseCallback, CallbackList
from stable_baselines3.common.logger import configure as configure_sb3_logger
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv, VecMonitor

from acromonk_bt.atomic import atomic_write
from acromonk_bt.control.rl_policy import DEFAULT_POLICY_RATE_HZ, NumpyPolicy, RLPolicy
from acromonk_bt.errors import UsageError, require_at_least
from acromonk_bt.rl.clone import CloneConfig, warm_start
from acromonk_bt.rl.curve import CURVE_CSV, CurveRow, best_row, write_curve
from acromonk_bt.rl.env import AcroMonkBFEnv, BFEnvConfig
from acromonk_bt.rl.episode import BFSwing
from acromonk_bt.rl.export import load_actor, policy_from_model
from acromonk_bt.rl.landing import (
    PLAN_TRACKER_MAX_SWING_S,
    LandingSummary,
    landing_trials,
    plan_tracker,
)

log = logging.getLogger(__name__)

WARM_START = "warm_start.zip"  # the clone, before any PPO update
EVAL_FIRST_SEED = 1_000  # the curve's trials; apart from rl evaluate's 0-99 that judge the result


@dataclass(frozen=True)
class TrainConfig:
    """One training run; PPO settings not named here are SB3's defaults."""

    total_timesteps: int = 2_000_000  # PPO steps (decisions); 0 with a warm start: the clone
    seed: int = 0
    n_envs: int = 2  # worker processes (SubprocVecEnv); 1: in this process
    eval_every_steps: int = 50_000
    eval_trials: int = 20  # landing trials per evaluation, seeds EVAL_FIRST_SEED...
    eval_start_noise: float = 1.0  # times sigma_BR0, as the 100 trials
    eval_policy_rate_hz: float = DEFAULT_POLICY_RATE_HZ  # as RLPolicy flies it on the robot
    progress_every_steps: int = 20_000
    max_wall_s: float | None = None  # the training budget: stop (then evaluate) after this
    # PPO (SB3 defaults: gamma 0.99, n_steps 2048 per env, batch 64, 10 epochs, lr 3e-4)
    gamma: float = 0.99
    n_steps: int = 2048
    batch_size: int = 64
    learning_rate: float = 3e-4
    # start-state curriculum: the env's arrival-start probability falls linearly to 0 at this
    # fraction of the run's steps or of its budget, whichever comes first (0: held all run)
    arrival_anneal_fraction: float = 0.0
    # fine-tuning a warm start (SB3's defaults: std 1, i.e. 3 N m of exploration noise,
    # learning rate 3e-4, clip 0.2, no KL stop)
    fine_tune_std: float = 0.1
    fine_tune_learning_rate: float = 3e-5
    fine_tune_clip_range: float = 0.05
    target_kl: float | None = None  # SB3: stop an update's epochs past 1.5 x this
    # value warm-up: the first this many steps of a fine-tune update only the critic, on the
    # warm start's own rollouts (its actor and std frozen), so the first actor updates see
    # advantages from a critic that knows what the swing pays (0: none)
    value_warmup_steps: int = 0
    value_warmup_learning_rate: float = 1e-3

    def __post_init__(self) -> None:
        require_at_least("rl train", self, ("total_timesteps", "value_warmup_steps"), minimum=0)
        require_at_least("rl train", self, ("n_envs", "eval_every_steps", "eval_trials", "n_steps"))
        require_at_least("rl train", self, ("batch_size", "progress_every_steps"), minimum=2)
        if self.max_wall_s is not None and not self.max_wall_s > 0.0:
            raise UsageError("rl train", f"budget {self.max_wall_s} s", "use a positive time")
        if not 0.0 < self.gamma <= 1.0:
            raise UsageError("rl train", f"gamma {self.gamma}", "use 0 < gamma <= 1")
        if self.target_kl is not None and not self.target_kl > 0.0:
            raise UsageError("rl train", f"target KL {self.target_kl}", "use a positive value")
        if not 0.0 <= self.arrival_anneal_fraction <= 1.0:
            raise UsageError(
                "rl train", f"arrival anneal fraction {self.arrival_anneal_fraction}", "use 0..1"
            )


def _env_factory(env_config: BFEnvConfig):
    def make() -> AcroMonkBFEnv:
        return AcroMonkBFEnv(env_config)

    return make


def make_vec_env(env_config: BFEnvConfig, n_envs: int, seed: int) -> VecEnv:
    """``n_envs`` envs (worker processes when more than one), env i seeded ``seed + i``."""
    factories = [_env_factory(env_config) for _ in range(n_envs)]
    vec = SubprocVecEnv(factories) if n_envs > 1 else DummyVecEnv(factories)
    vec = VecMonitor(vec, info_keywords=("is_success",))
    vec.seed(seed)
    return vec


class _Clock:
    """Wall time of the run, and training throughput with the evaluations taken out."""

    def __init__(self, first_steps: int) -> None:
        self.start_s = time.perf_counter()
        self.eval_s = 0.0
        self.first_steps = first_steps  # > 0 when resuming

    def wall_s(self) -> float:
        return time.perf_counter() - self.start_s

    def training_rate(self, steps: int) -> float:
        train_s = self.wall_s() - self.eval_s
        return (steps - self.first_steps) / max(train_s, 1e-9)


class _Progress(BaseCallback):
    """Logs steps, steps per second and the recent episodes' return, length and success;
    stops the run once ``max_wall_s`` have passed."""

    def __init__(self, every_steps: int, max_wall_s: float | None, clock: _Clock) -> None:
        super().__init__()
        self.every_steps, self.max_wall_s, self.clock = every_steps, max_wall_s, clock
        self._next = every_steps
        self._returns: list[float] = []
        self._lengths: list[int] = []
        self._successes: list[bool] = []

    def _on_step(self) -> bool:
        for info, done in zip(self.locals["infos"], self.locals["dones"], strict=True):
            if done and "episode" in info:
                self._returns.append(float(info["episode"]["r"]))
                self._lengths.append(int(info["episode"]["l"]))
                self._successes.append(bool(info.get("is_success", False)))
        if self.num_timesteps >= self._next and self._returns:
            self._next += self.every_steps
            log.info(
                "steps %d (%.0f/s): %d episodes, return %.1f, length %.0f, reached q_F %.2f",
                self.num_timesteps,
                self.clock.training_rate(self.num_timesteps),
                len(self._returns),
                np.mean(self._returns),
                np.mean(self._lengths),
                np.mean(self._successes),
            )
            self._returns, self._lengths, self._successes = [], [], []
        if self.max_wall_s is not None and self.clock.wall_s() > self.max_wall_s:
            log.info("budget %.0f s spent at %d steps: stop", self.max_wall_s, self.num_timesteps)
            return False
        return True


class _Curriculum(BaseCallback):
    """Lowers the envs' arrival-start probability linearly to 0 at ``fraction`` of the run:
    of its steps, or of its wall-time budget if that comes first."""

    def __init__(
        self, start_probability: float, fraction: float, config: TrainConfig, clock: _Clock
    ) -> None:
        super().__init__()
        self.start_probability, self.fraction, self.config = start_probability, fraction, config
        self.clock = clock

    def _on_rollout_start(self) -> None:
        done = self.num_timesteps / max(self.config.total_timesteps, 1)
        if self.config.max_wall_s is not None:
            done = max(done, self.clock.wall_s() / self.config.max_wall_s)
        left = max(0.0, 1.0 - done / self.fraction)
        self.training_env.env_method("set_arrival_start_probability", self.start_probability * left)

    def _on_step(self) -> bool:
        return True


class _Evaluation(BaseCallback):
    """Every ``every_steps`` (and at the start and the end): checkpoint, numpy export,
    landing trials, a ``curve.csv`` row, and ``best.zip``/``best.npz``."""

    def __init__(
        self, config: TrainConfig, env_config: BFEnvConfig, out_dir: Path, clock: _Clock
    ) -> None:
        super().__init__()
        self.config, self.env_config, self.out_dir = config, env_config, out_dir
        self.clock = clock
        self.swing = BFSwing(
            replace(
                env_config.swing,
                start_noise_scale=config.eval_start_noise,
                arrival_start_probability=0.0,
                mission_start_probability=0.0,
            )
        )
        self.seeds = range(EVAL_FIRST_SEED, EVAL_FIRST_SEED + config.eval_trials)
        self.rows: list[CurveRow] = []
        self.tvlqr: LandingSummary | None = None
        self._next = 0
        self._last_steps = 0

    def _trials(self, controller, max_swing_s: float, plan=None) -> LandingSummary:
        noise = self.env_config.obs_noise_std
        return LandingSummary.of(
            landing_trials(controller, self.swing, self.seeds, noise, max_swing_s, plan)
        )

    def evaluate(self) -> None:
        start_s = time.perf_counter()
        if self.tvlqr is None:
            tracker, plan = plan_tracker("tvlqr", self.swing)
            self.tvlqr = self._trials(tracker, PLAN_TRACKER_MAX_SWING_S, plan)
            log.info("TVLQR on the same trials: %d of %d", self.tvlqr.landed, len(self.seeds))
        steps = int(self.num_timesteps)
        name = f"checkpoints/step_{steps:09d}"
        self.model.save(self.out_dir / f"{name}.zip")
        numpy_policy = policy_from_model(self.model, self.env_config, note=f"{name}.zip")
        numpy_policy.save(self.out_dir / f"{name}.npz")
        policy = RLPolicy(numpy_policy, self.config.eval_policy_rate_hz)
        summary = self._trials(policy, self.env_config.episode_s)
        self.clock.eval_s += time.perf_counter() - start_s
        row = CurveRow.of(
            steps,
            self.clock.wall_s(),
            self.clock.training_rate(steps),
            f"{name}.zip",
            summary,
            self.tvlqr,
        )
        self.rows.append(row)
        write_curve(self.out_dir / CURVE_CSV, self.rows)
        log.info(
            "steps %d: lands %d of %d (%.3f J per landing, %.2f s), TVLQR %d (%.3f J)",
            steps,
            row.landed,
            row.trials,
            row.energy_landed_j,
            row.swing_s_landed,
            row.tvlqr_landed,
            row.tvlqr_energy_landed_j,
        )
        if best_row(self.rows) is row:
            for ext in ("zip", "npz"):
                shutil.copyfile(self.out_dir / f"{name}.{ext}", self.out_dir / f"best.{ext}")
        self._last_steps = steps

    def _on_training_start(self) -> None:
        self._next = self.num_timesteps
        self._on_step()

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next:
            self._next += self.config.eval_every_steps
            self.evaluate()
        return True

    def _on_training_end(self) -> None:
        if self._last_steps != self.num_timesteps:
            self.evaluate()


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
    model.target_kl = config.target_kl


def actor_parameters(model: PPO) -> list[torch.nn.Parameter]:
    """The actor's parameters: its MLP, its output layer and the action std."""
    policy = model.policy
    return [
        *policy.mlp_extractor.policy_net.parameters(),
        *policy.action_net.parameters(),
        policy.log_std,
    ]


class _ValueWarmup(BaseCallback):
    """For the first ``steps`` of the run the actor is frozen (PPO's updates then fit only
    the critic, at ``learning_rate``); after that, the fine-tune learning rate for both."""

    def __init__(self, steps: int, learning_rate: float, fine_tune_learning_rate: float) -> None:
        super().__init__()
        self.steps, self.learning_rate = steps, learning_rate
        self.fine_tune_learning_rate = fine_tune_learning_rate
        self.first_steps = 0

    def _on_training_start(self) -> None:
        self.first_steps = int(self.num_timesteps)

    def _on_rollout_start(self) -> None:
        frozen = self.num_timesteps - self.first_steps < self.steps
        for parameter in actor_parameters(self.model):
            parameter.requires_grad_(not frozen)
        rate = self.learning_rate if frozen else self.fine_tune_learning_rate
        self.model.lr_schedule = lambda _progress: rate

    def _on_step(self) -> bool:
        return True


def _start_actor_from(model: PPO, path: Path, env_config: BFEnvConfig) -> None:
    """The actor of the exported policy ``path``, which must be for the env's support."""
    policy = NumpyPolicy.load(path)
    support = env_config.swing.support.value
    if policy.meta.get("support") != support:
        raise UsageError(
            str(path), f"a policy for {policy.meta.get('support')}", f"give one for {support}"
        )
    load_actor(model, policy)


def train(
    config: TrainConfig,
    out_dir: Path,
    env_config: BFEnvConfig | None = None,
    resume: Path | None = None,
    clone: CloneConfig | None = None,
    fine_tune: bool = False,
    actor_from: Path | None = None,
) -> PPO:
    """Train (or continue ``resume``, or first clone ``clone.expert``, or fine-tune the
    actor of the exported policy ``actor_from``) and save ``final.zip``
    and ``final.npz``, ``best.zip`` and ``best.npz``, ``checkpoints/``, ``curve.csv`` and
    ``run.json`` (the configuration, versions, and the budget spent) under ``out_dir``;
    with ``clone`` also ``warm_start.zip``."""
    if config.total_timesteps == 0 and clone is None:
        raise UsageError("rl train", "--steps 0", "only with --warm-start (the clone alone)")
    if resume is not None and not resume.is_file():
        raise UsageError(str(resume), "no such checkpoint", "give a .zip saved by rl train")
    torch.set_num_threads(1)
    (out_dir / "checkpoints").mkdir(parents=True, exist_ok=True)
    env_config = env_config if env_config is not None else BFEnvConfig()
    env = make_vec_env(env_config, config.n_envs, config.seed)
    try:
        return _train(config, out_dir, env_config, env, resume, clone, fine_tune, actor_from)
    finally:
        env.close()


def _train(
    config: TrainConfig,
    out_dir: Path,
    env_config: BFEnvConfig,
    env: VecEnv,
    resume: Path | None,
    clone: CloneConfig | None,
    fine_tune: bool,
    actor_from: Path | None,
) -> PPO:
    if resume is not None:
        model = PPO.load(resume, env=env, device="cpu")
        model.set_random_seed(config.seed)
    else:
        model = PPO(
            "MlpPolicy",
            env,
            seed=config.seed,
            device="cpu",
            gamma=config.gamma,
            n_steps=config.n_steps,
            batch_size=config.batch_size,
            learning_rate=config.learning_rate,
        )
    if actor_from is not None:
        _start_actor_from(model, actor_from, env_config)
    # SB3's per-update metrics (train/approx_kl, explained_variance, std, ...): progress.csv
    model.set_logger(configure_sb3_logger(str(out_dir), ["csv"]))
    run = {
        "train": asdict(config),
        "env": asdict(env_config),
        "resumed_from": str(resume) if resume else None,
        "warm_start": asdict(clone) if clone else None,
        "fine_tune": fine_tune,
        "actor_from": str(actor_from) if actor_from else None,
        "versions": {
            "python": platform.python_version(),
            "torch": torch.__version__,
            "stable_baselines3": stable_baselines3.__version__,
            "gymnasium": gymnasium.__version__,
        },
    }
    _write_json(out_dir / "run.json", run)
    if clone is not None:
        start = time.perf_counter()
        run["clone_rounds"] = warm_start(model, env_config, clone)
        run["clone_s"] = time.perf_counter() - start
        _write_json(out_dir / "run.json", run)
        model.save(out_dir / WARM_START)
        if config.total_timesteps == 0:  # the clone alone
            model.save(out_dir / "final.zip")
            policy_from_model(model, env_config, note="clone").save(out_dir / "final.npz")
            return model
    tuning = clone is not None or fine_tune or actor_from is not None
    if tuning:
        _fine_tune_settings(model, config)
    clock = _Clock(int(model.num_timesteps))
    evaluation = _Evaluation(config, env_config, out_dir, clock)
    progress = _Progress(config.progress_every_steps, config.max_wall_s, clock)
    callbacks: list[BaseCallback] = [evaluation, progress]
    arrival = env_config.swing.arrival_start_probability
    if arrival > 0.0 and config.arrival_anneal_fraction > 0.0:
        callbacks.append(_Curriculum(arrival, config.arrival_anneal_fraction, config, clock))
    if tuning and config.value_warmup_steps > 0:
        callbacks.append(
            _ValueWarmup(
                config.value_warmup_steps,
                config.value_warmup_learning_rate,
                config.fine_tune_learning_rate,
            )
        )
    model.learn(
        config.total_timesteps,
        callback=CallbackList(callbacks),
        reset_num_timesteps=resume is None,
    )
    model.save(out_dir / "final.zip")
    policy_from_model(model, env_config, note="final.zip").save(out_dir / "final.npz")
    steps = int(model.num_timesteps) - clock.first_steps
    best = best_row(evaluation.rows)
    run["budget"] = {
        "steps": steps,
        "wall_s": clock.wall_s(),
        "eval_s": clock.eval_s,
        "steps_per_s": clock.training_rate(int(model.num_timesteps)),
        "n_envs": config.n_envs,
        "best_checkpoint": best.checkpoint,
        "best_landed": best.landed,
        "best_energy_landed_j": best.energy_landed_j,
    }
    _write_json(out_dir / "run.json", run)
    return model
