"""Warm start for PPO: behaviour cloning of a plan tracker that lands (TVLQR or PD) into the
SB3 MlpPolicy's own actor, so ``rl export``, ``RLPolicy`` and PPO fine-tuning work unchanged.

PPO from scratch with the paper's reward parks the hook behind the bar (docs/rl.md); the
trackers land from the same release. The expert is fed the true pinned state and labels
every tick with its torque / the torque limit; the learner's input is that state plus the
env's observation noise. Round 0 lets the expert fly, perturbed (DART: a held random torque
added to what it applies), so the data covers the states around its own path; each later
round lets the current clone fly (DAgger) and the expert labels the states the clone visits.
Every episode picks its update rate from ``rates_hz`` and holds the torque in between, as
``RLPolicy`` does at run time (80 Hz on the robot).
"""

from __future__ import annotations

import copy
import logging
import math
from dataclasses import dataclass

import numpy as np
import torch
from stable_baselines3 import PPO

from acromonk_bt.control.base import Controller
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import make_controller
from acromonk_bt.control.rl_policy import RLPolicy
from acromonk_bt.errors import UsageError, require_at_least
from acromonk_bt.rl.env import BFEnvConfig
from acromonk_bt.rl.episode import BFSwing
from acromonk_bt.rl.export import policy_from_model
from acromonk_bt.rl.landing import landing_trials
from acromonk_bt.trajectory import Trajectory

log = logging.getLogger(__name__)

EXPERTS = ("tvlqr", "pd")
EVAL_SEED_OFFSET = 20_000  # the rounds' landing checks never share seeds with their data


@dataclass(frozen=True)
class CloneConfig:
    """The data and the fit (the network is SB3's MlpPolicy default)."""

    expert: str = "tvlqr"
    # the expert's closest-point search on its plan (s): labels the clone's states by where
    # they are on the plan, not by the clock, so a clone that runs early or late is led back
    closest_point_window_s: float | None = None
    seed: int = 0
    expert_episodes: int = 150
    dagger_rounds: int = 4
    dagger_episodes: int = 100
    rates_hz: tuple[float, ...] = (80.0, 250.0)
    perturbation_nm: float = 0.1  # DART: std of the torque added to the expert's in round 0
    perturbation_hold_s: float = 0.05
    epochs_per_round: int = 30
    batch_size: int = 256
    learning_rate: float = 1e-3
    check_trials: int = 50  # landing trials (80 Hz, numpy) after each round: the best is kept
    # A clone's episode ends once it is this far from the plan at the clock (q rad, dq
    # rad/s, before the plan's end): the expert's labels index its plan by the clock, so off
    # the plan they would contradict each other (measured: rounds without this made the clone
    # worse each time, 0.90 -> 0.35 -> 0 landings).
    dagger_max_error: tuple[float, float] = (0.2, 2.0)

    def __post_init__(self) -> None:
        if self.expert not in EXPERTS:
            raise UsageError("rl train", f"--warm-start {self.expert}", "one of tvlqr, pd")
        require_at_least("rl train", self, ("expert_episodes", "epochs_per_round", "batch_size"))
        if self.dagger_rounds < 0 or self.dagger_episodes < 1:
            raise UsageError("rl train", "DAgger rounds must be >= 0 with >= 1 episode each")


def expert_for(swing: BFSwing, config: CloneConfig) -> tuple[Controller, Trajectory]:
    """The expert for ``swing``'s support and the plan it tracks (the shipped BF plan)."""
    support = swing.config.support
    robot = swing.backend.scene.robot
    window = config.closest_point_window_s if config.expert == "tvlqr" else None
    controller = make_controller(config.expert, robot, support, closest_point_window_s=window)
    return controller, load_plan("BF", support)


def _episode(
    swing: BFSwing,
    expert: Controller,
    plan: Trajectory,
    learner: RLPolicy | None,
    env_config: BFEnvConfig,
    clone_config: CloneConfig,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray, bool]:
    """One swing from the release to q_F (or a collision, or the episode's end): the noisy
    observations, the expert's labels and whether q_F was reached."""
    limit_nm = env_config.reward.torque_limit_nm
    period_s = swing.backend.control_period_s
    rate_hz = float(rng.choice(clone_config.rates_hz))
    x = swing.start(rng)
    expert.reset(plan)
    if learner is not None:
        learner.period_s = 1.0 / rate_hz
        learner.reset(None)
    target = swing.geometry.q_target_rad
    tolerance = env_config.reward.target_tolerance_rad
    hold_ticks = max(round(1.0 / (rate_hz * period_s)), 1)
    kick_ticks = max(round(clone_config.perturbation_hold_s / period_s), 1)
    observations, labels = [], []
    held_nm, kick_nm = 0.0, 0.0
    for k in range(round(env_config.episode_s / period_s)):
        if np.linalg.norm(x[:2] - target) < tolerance:
            return np.array(observations), np.array(labels), True
        obs = x + rng.normal(0.0, env_config.obs_noise_std, 4)
        t_s = k * period_s
        label_nm = expert.torque(t_s, x)
        observations.append(obs)
        labels.append(label_nm / limit_nm)
        if learner is not None:
            u_nm = learner.torque(t_s, obs)
        else:
            if k % hold_ticks == 0:
                held_nm = label_nm
            if k % kick_ticks == 0:
                kick_nm = rng.normal(0.0, clone_config.perturbation_nm)
            u_nm = min(max(held_nm + kick_nm, -limit_nm), limit_nm)
        swing.step(u_nm)
        x = swing.state()
        if swing.collided() or swing.support_lost():
            break
        if learner is not None and t_s + period_s < plan.duration_s:
            error = np.abs(x - plan.state(t_s + period_s))
            q_max, dq_max = clone_config.dagger_max_error
            if error[:2].max() > q_max or error[2:].max() > dq_max:
                break
    return np.array(observations), np.array(labels), False


def collect(
    swing: BFSwing,
    expert: Controller,
    plan: Trajectory,
    learner: RLPolicy | None,
    episodes: int,
    env_config: BFEnvConfig,
    clone_config: CloneConfig,
    rng: np.random.Generator,
) -> tuple[np.ndarray, np.ndarray, float]:
    """``episodes`` swings flown by ``learner`` (None: the perturbed expert): observations
    (N, 4), labels (N,) in torque-limit units, and the fraction that reached q_F."""
    runs = [
        _episode(swing, expert, plan, learner, env_config, clone_config, rng)
        for _ in range(episodes)
    ]
    obs = np.concatenate([r[0] for r in runs if len(r[0])])
    labels = np.clip(np.concatenate([r[1] for r in runs if len(r[1])]), -1.0, 1.0)
    return obs, labels, float(np.mean([r[2] for r in runs]))


def fit(model: PPO, obs: np.ndarray, labels: np.ndarray, config: CloneConfig, seed: int) -> float:
    """Regress the actor's mean action on the labels (MSE, Adam); returns the last epoch's
    mean loss. The critic and the action std are left alone."""
    policy = model.policy
    actor = [*policy.mlp_extractor.policy_net.parameters(), *policy.action_net.parameters()]
    optimiser = torch.optim.Adam(actor, lr=config.learning_rate)
    x = torch.as_tensor(obs, dtype=torch.float32)
    y = torch.as_tensor(labels, dtype=torch.float32).reshape(-1, 1)
    generator = torch.Generator().manual_seed(seed)
    loss_sum = math.nan
    for _ in range(config.epochs_per_round):
        order = torch.randperm(len(x), generator=generator)
        loss_sum, batches = 0.0, 0
        for start in range(0, len(x), config.batch_size):
            idx = order[start : start + config.batch_size]
            features = policy.extract_features(x[idx], policy.pi_features_extractor)
            mean = policy.action_net(policy.mlp_extractor.forward_actor(features))
            loss = torch.nn.functional.mse_loss(mean, y[idx])
            optimiser.zero_grad()
            loss.backward()
            optimiser.step()
            loss_sum, batches = loss_sum + loss.item(), batches + 1
        loss_sum /= batches
    return loss_sum


def warm_start(model: PPO, env_config: BFEnvConfig, config: CloneConfig) -> list[dict]:
    """Clone ``config.expert`` into ``model``'s actor (in place), leaving it at the round
    whose clone landed most often (then: least elbow work). One log row per round: samples,
    reach rate of the round's episodes, fit loss, landing rate and energy of the clone."""
    torch.manual_seed(config.seed)
    rng = np.random.default_rng(config.seed)
    swing = BFSwing(env_config.swing)
    expert, plan = expert_for(swing, config)
    obs, labels = np.zeros((0, 4)), np.zeros(0)
    history, best, best_key = [], None, None
    for round_ in range(config.dagger_rounds + 1):
        learner = None
        if round_ > 0:
            learner = RLPolicy(policy_from_model(model, env_config), config.rates_hz[0])
        episodes = config.expert_episodes if round_ == 0 else config.dagger_episodes
        new_obs, new_labels, reached = collect(
            swing, expert, plan, learner, episodes, env_config, config, rng
        )
        obs, labels = np.concatenate([obs, new_obs]), np.concatenate([labels, new_labels])
        loss = fit(model, obs, labels, config, config.seed + round_)
        clone = RLPolicy(policy_from_model(model, env_config), config.rates_hz[0])
        first = EVAL_SEED_OFFSET + round_ * config.check_trials
        trials = landing_trials(
            clone,
            BFSwing(env_config.swing),
            range(first, first + config.check_trials),
            env_config.obs_noise_std,
            env_config.episode_s,
        )
        row = {
            "round": round_,
            "samples": len(obs),
            "reached": reached,
            "loss": loss,
            "landed": sum(t.landed for t in trials) / len(trials),
            "energy_j": float(np.mean([t.energy_j for t in trials])),
        }
        log.info(
            "clone round %d: %d samples, %.2f of its episodes reached q_F, loss %.4f, "
            "clone lands %.2f at %g Hz (%.2f J)",
            round_,
            row["samples"],
            reached,
            loss,
            row["landed"],
            config.rates_hz[0],
            row["energy_j"],
        )
        history.append(row)
        key = (row["landed"], -row["energy_j"])
        if best_key is None or key > best_key:
            best_key, best = key, copy.deepcopy(model.policy.state_dict())
    model.policy.load_state_dict(best)
    return history
