"""What each change to the Table III reward pays for fixed behaviours (a swing that lands,
a swing that parks the hook behind the bar, no torque at all), measured in the env.

A reward is right for PPO when the behaviour it should learn earns the most. One rollout
per seed records every term, the start's and the end's per-state rewards, the elbow work
and the landing; each variant's return is computed from that record, so all variants judge
the same episodes. Returns are undiscounted sums over the episode.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acromonk_bt.control.base import Controller
from acromonk_bt.rl.env import AcroMonkBFEnv, BFEnvConfig
from acromonk_bt.rl.reward import POTENTIAL_TERMS, state_rewards
from acromonk_bt.trajectory import Trajectory

# name -> (landing pay-off, potential scale or None for Table III's per-step terms, energy
# weight per J); each row adds one change to the one before, as the "landing" recipe does
VARIANTS: dict[str, tuple[float, float | None, float]] = {
    "table3": (0.0, None, 0.0),
    "+ landing 300": (300.0, None, 0.0),
    "+ potential x10": (300.0, 10.0, 0.0),
    "+ energy 1/J": (300.0, 10.0, 1.0),
}


@dataclass(frozen=True)
class EpisodeRecord:
    """One episode flown with the paper's reward, everything a variant needs."""

    terms: dict[str, float]  # Table III's terms summed over the episode
    potential_start: float  # sum of the POTENTIAL_TERMS at the start and the last state
    potential_end: float
    abs_work_j: float  # sum of |u dq2|
    reached: bool
    landed: bool
    collided: bool
    swing_s: float

    def variant_return(
        self, landing_reward: float, potential_scale: float | None, energy_weight_per_j: float
    ) -> float:
        total = sum(v for k, v in self.terms.items() if k != "r_landed")
        if potential_scale is not None:
            total -= sum(self.terms[k] for k in POTENTIAL_TERMS)
            total += potential_scale * (self.potential_end - self.potential_start)
        return total + landing_reward * self.landed - energy_weight_per_j * self.abs_work_j


class Passive(Controller):
    """No torque at all: the swing the release alone gives."""

    requires_trajectory = False

    def _compute(self, t_s: float, x: np.ndarray) -> float:
        return 0.0


def _potential(env: AcroMonkBFEnv, x: np.ndarray) -> float:
    """Table III's per-state rewards (unscaled) in the pinned state ``x``."""
    p = env.swing.swing_groove(x[:2])
    return sum(state_rewards(p, x[:2], env.swing.geometry, env.config.reward).values())


def record_episode(
    controller: Controller, plan: Trajectory | None, env: AcroMonkBFEnv, seed: int
) -> EpisodeRecord:
    """Fly ``controller`` on the env's noisy observation for one seeded episode of ``env``
    (Table III per-step terms, one tick per step; its landing reward only says whether the
    catch seated the hook)."""
    cfg = env.config
    if cfg.shaping != "table3" or cfg.action_repeat != 1 or cfg.landing_reward <= 0.0:
        raise ValueError("record_episode needs table3 shaping, 1 tick a step, a landing reward")
    obs, info = env.reset(seed=seed)
    controller.reset(plan)
    start = _potential(env, info["x"])
    period_s = 1.0 / cfg.swing.control_rate_hz
    terms: dict[str, float] = {}
    abs_work_j, t_s = 0.0, 0.0
    while True:
        u_nm = controller.torque(t_s, np.asarray(obs, dtype=float))
        obs, _, terminated, truncated, info = env.step(
            np.array([u_nm / env.torque_limit_nm], np.float32)
        )
        t_s += period_s
        for key, value in info["terms"].items():
            terms[key] = terms.get(key, 0.0) + value
        abs_work_j += abs(info["elbow_work_j"])
        if terminated or truncated:
            break
    return EpisodeRecord(
        terms,
        start,
        _potential(env, info["x"]),
        abs_work_j,
        reached=bool(info["reached"]),
        landed=bool(info.get("landed", False)),
        collided=bool(info["collision"]),
        swing_s=t_s,
    )


def audit(
    behaviours: dict[str, tuple[Controller, Trajectory | None]],
    seeds: range,
    episode_s: float,
    env_config: BFEnvConfig | None = None,
) -> dict[str, list[EpisodeRecord]]:
    """Each behaviour's (controller, plan) records over ``seeds`` (the env's observation
    noise and start states, episodes of ``episode_s``, the paper's catch at q_F)."""
    base = env_config if env_config is not None else BFEnvConfig()
    env = AcroMonkBFEnv(
        BFEnvConfig(
            swing=base.swing,
            reward=base.reward,
            episode_s=episode_s,
            obs_noise_std=base.obs_noise_std,
            landing_reward=1.0,
        )
    )
    return {
        name: [record_episode(controller, plan, env, seed) for seed in seeds]
        for name, (controller, plan) in behaviours.items()
    }
