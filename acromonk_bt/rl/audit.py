"""What each change to the Table III reward pays for fixed behaviours (a swing that lands,
a swing that parks the hook behind the bar, no torque, a collision at once), in the env.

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
from acromonk_bt.rl.reward import POTENTIAL_TERMS, landing_pay, state_rewards
from acromonk_bt.trajectory import Trajectory


@dataclass(frozen=True)
class Variant:
    """One reward: Table III plus the changes set here (0 / None: as printed)."""

    landing_reward: float = 0.0
    potential_scale: float | None = None  # None: r_tb+ and r_tc paid per step as printed
    energy_weight_per_j: float = 0.0
    elbow_vel_penalty_cap: float | None = None
    collision_per_tick_left: float = 0.0
    distance_potential_per_m: float = 0.0
    landing_needs_seated_support: bool = False  # the landing pays only with it seated


# each row adds one change to the one before; "+ collision 1/tick left" is the "landing"
# recipe's reward, "+ distance potential" the change proposed after its budgeted run, the
# "fine-tune: energy 30/J" the first fine-tune recipe's (the landing recipe with the elbow's
# work charged 30 per J), the last rows this session's: the landing paid only with the
# support hook still seated, and the work charged more
VARIANTS: dict[str, Variant] = {
    "table3": Variant(),
    "+ landing 300": Variant(300.0),
    "+ potential x10": Variant(300.0, 10.0),
    "+ energy 1/J": Variant(300.0, 10.0, 1.0),
    "+ r_vel cap 1": Variant(300.0, 10.0, 1.0, 1.0),
    "+ collision 1/tick left": Variant(300.0, 10.0, 1.0, 1.0, 1.0),
    "+ distance potential 30/m": Variant(300.0, 10.0, 1.0, 1.0, 1.0, 30.0),
    "fine-tune: energy 30/J": Variant(300.0, 10.0, 30.0, 1.0, 1.0),
    "+ landing only with the support seated": Variant(300.0, 10.0, 30.0, 1.0, 1.0, 0.0, True),
    "+ energy 60/J": Variant(300.0, 10.0, 60.0, 1.0, 1.0, 0.0, True),
    "+ energy 100/J": Variant(300.0, 10.0, 100.0, 1.0, 1.0, 0.0, True),
}


def landing_work_slope(records: list[EpisodeRecord], variant: Variant) -> float:
    """Least-squares slope of ``variant``'s return against |work| (per J) over the landed
    episodes: negative when a landing with less work pays more (nan: < 2 landings)."""
    landed = [r for r in records if r.landed]
    work = np.array([r.abs_work_j for r in landed])
    if len(landed) < 2 or np.ptp(work) == 0.0:
        return float("nan")
    returns = np.array([r.variant_return(variant) for r in landed])
    return float(np.polyfit(work, returns, 1)[0])


@dataclass(frozen=True)
class EpisodeRecord:
    """One episode flown with the paper's reward, everything a variant needs."""

    terms: dict[str, float]  # Table III's terms summed over the episode
    r_vel_ticks: np.ndarray  # r_vel at each tick, to cap
    potential_start: float  # sum of the POTENTIAL_TERMS at the start and the last state
    potential_end: float
    distance_start_m: float  # the swing groove's distance to the target bar
    distance_end_m: float
    abs_work_j: float  # sum of |u dq2|
    ticks_left: int  # of the episode's length, when it ended
    reached: bool
    landed: bool
    support_seated: bool  # after the catch
    collided: bool
    swing_s: float

    def variant_return(self, variant: Variant) -> float:
        total = sum(v for k, v in self.terms.items() if k != "r_landed")
        if variant.potential_scale is not None:
            total -= sum(self.terms[k] for k in POTENTIAL_TERMS)
            total += variant.potential_scale * (self.potential_end - self.potential_start)
        if variant.elbow_vel_penalty_cap is not None:
            total -= self.terms["r_vel"]
            total += float(np.maximum(self.r_vel_ticks, -variant.elbow_vel_penalty_cap).sum())
        total += landing_pay(
            variant.landing_reward,
            self.landed,
            self.support_seated,
            variant.landing_needs_seated_support,
        )
        total -= variant.energy_weight_per_j * self.abs_work_j
        total -= variant.distance_potential_per_m * (self.distance_end_m - self.distance_start_m)
        return total - variant.collision_per_tick_left * self.ticks_left * self.collided


class Constant(Controller):
    """A constant torque: 0 is the swing the release alone gives; -3 N m drives the swing
    hook back into the back bar at once (a collision)."""

    requires_trajectory = False

    def __init__(self, torque_nm: float) -> None:
        super().__init__()
        self.torque_nm = torque_nm

    def _compute(self, t_s: float, x: np.ndarray) -> float:
        return self.torque_nm


def _potential(env: AcroMonkBFEnv, x: np.ndarray) -> float:
    """Table III's per-state rewards (unscaled) in the pinned state ``x``."""
    p = env.swing.swing_groove(x[:2])
    return sum(state_rewards(p, x[:2], env.swing.geometry, env.config.reward).values())


def _distance_m(env: AcroMonkBFEnv, x: np.ndarray) -> float:
    """The swing groove's distance to the target bar in the pinned state ``x``."""
    return env.target_bar_distance_m(env.swing.swing_groove(x[:2]))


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
    start, distance_start_m = _potential(env, info["x"]), _distance_m(env, info["x"])
    period_s = 1.0 / cfg.swing.control_rate_hz
    terms: dict[str, float] = {}
    abs_work_j, t_s, r_vel_ticks = 0.0, 0.0, []
    while True:
        u_nm = controller.torque(t_s, np.asarray(obs, dtype=float))
        obs, _, terminated, truncated, info = env.step(
            np.array([u_nm / env.torque_limit_nm], np.float32)
        )
        t_s += period_s
        for key, value in info["terms"].items():
            terms[key] = terms.get(key, 0.0) + value
        abs_work_j += abs(info["elbow_work_j"])
        r_vel_ticks.append(info["terms"]["r_vel"])
        if terminated or truncated:
            break
    return EpisodeRecord(
        terms,
        np.array(r_vel_ticks),
        start,
        _potential(env, info["x"]),
        distance_start_m,
        _distance_m(env, info["x"]),
        abs_work_j,
        round(env.config.episode_s * cfg.swing.control_rate_hz) - round(t_s / period_s),
        reached=bool(info["reached"]),
        landed=bool(info.get("landed", False)),
        support_seated=bool(info.get("support_seated", False)),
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
