"""``AcroMonkBF-v0``: the BF swing in the MuJoCo contact scene as a Gymnasium env (paper
Sec. III-C2). Needs the ``[rl]`` extra; nothing outside ``acromonk_bt.rl`` imports it."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import gymnasium as gym
import numpy as np

from acromonk_bt.control.rl_policy import PAPER_EPISODE_S
from acromonk_bt.errors import UsageError
from acromonk_bt.rl.episode import BFSwing, SwingConfig
from acromonk_bt.rl.landing import catch
from acromonk_bt.rl.reward import (
    SHAPINGS,
    RewardConfig,
    elbow_work_penalty,
    landing_pay,
    potential_differences,
    reward_terms,
    state_rewards,
)

ENV_ID = "AcroMonkBF-v0"
DISTANCE_TERM = "r_distance"  # the distance potential's term (distance_potential_per_m)
OBS_VEL_BOUND_RAD_S = 30.0


@dataclass(frozen=True)
class BFEnvConfig:
    """Episode settings (paper: 2 s, observation noise sigma 0.025, torque limit 3 N m)."""

    swing: SwingConfig = field(default_factory=SwingConfig)
    reward: RewardConfig = field(default_factory=RewardConfig)
    episode_s: float = PAPER_EPISODE_S
    obs_noise_std: float = 0.025
    # Paper: the episode ends once ||q - q_F|| < Δq. False: it goes on and r_tar pays at
    # every step there. Ending there makes the paper's reward an invitation to hover: each
    # step near the target bar from above pays up to 3 (r_tb+), so 30 once is worth less
    # than resting the hook against the bar's back side (measured: policies park the groove
    # 3 cm behind the bar at 1.9 per step). Paying r_tar per step makes a seated hook,
    # which stays seated in the contact scene, the best place to be.
    end_at_target: bool = True
    # Not in the paper: at q_F (with end_at_target) fly the paper's catch in the sim and pay
    # this if the hook is then seated (the mission's success, which Table III never pays).
    landing_reward: float = 0.0
    # Not in the paper: pay ``landing_reward`` only if the support hook is still seated on
    # its bar after the catch too. A landing that pulls the old support hook out of its
    # groove leaves the mission's next back release nothing to lift, and the elbow leaves
    # at 8-13 rad/s (forward_5x's failures, docs/rl.md): that landing is not a success.
    landing_needs_seated_support: bool = False
    # Not in the paper: "potential" pays r_tb+ and r_tc as their change from step to step
    # (reward.potential_differences), so hovering by the bar stops paying; "table3" as printed.
    shaping: str = "table3"
    # with "potential": r_tb+ and r_tc (at most 3 + 0.2 per state) times this, so that
    # getting to the bar still pays about as much as the landing (a few tens)
    potential_scale: float = 10.0
    # Not in the paper, with "potential": also -this x the groove's distance to the target
    # bar (m) as a potential. Table III's rings reach 30 cm from the bar; the release leaves
    # the groove 0.68 m from it, where nothing but r_tc (0.003 at 3.4 rad) points the way.
    distance_potential_per_m: float = 0.0
    # Not in the paper: the elbow's mechanical work |u dq2| costs this per J, every step.
    energy_weight_per_j: float = 0.0
    # Control ticks per policy decision, the torque held in between (paper: 1, a decision
    # at 250 Hz; 3 is ~83 Hz, about the robot's 80 Hz policy rate). Rewards are summed
    # over the held ticks, and a collision or q_F inside them ends the step there.
    action_repeat: int = 1
    # Not in the paper: a collision (or losing the support) also costs this per control
    # tick the episode had left, so ending it early never beats flying on (Table III's
    # flat -20 is less than 2 s of the passive swing's r_vel, -142: policies learned to
    # push the hook into the back bar at once).
    collision_per_tick_left: float = 0.0

    def __post_init__(self) -> None:
        if self.shaping not in SHAPINGS:
            raise UsageError("rl env", f"shaping {self.shaping!r}", f"one of {', '.join(SHAPINGS)}")
        if self.distance_potential_per_m > 0.0 and self.shaping != "potential":
            raise UsageError("rl env", "a distance potential", "needs shaping 'potential'")
        if self.action_repeat < 1:
            raise UsageError("rl env", f"action repeat {self.action_repeat}", "use >= 1 tick")
        weights = (
            self.energy_weight_per_j,
            self.landing_reward,
            self.potential_scale,
            self.collision_per_tick_left,
            self.distance_potential_per_m,
        )
        if not min(weights) >= 0.0:
            raise UsageError(
                "rl env",
                "energy weight, landing reward, potential scale, collision charge and distance "
                "potential must be >= 0",
            )


class AcroMonkBFEnv(gym.Env):
    """One BF swing from the simulated back release to the front bar.

    Observation (float32, the support's pinned state plus N(0, ``obs_noise_std``) noise):

    ====  ======  =======  ==============  ===========================
    idx   name    unit     range           meaning
    ====  ======  =======  ==============  ===========================
    0     q1      rad      [-pi, pi]       support arm from vertical
    1     q2      rad      [-pi, pi]       elbow
    2     dq1     rad/s    [-30, 30]       support arm rate
    3     dq2     rad/s    [-30, 30]       elbow rate
    ====  ======  =======  ==============  ===========================

    Action (float32): index 0, the elbow torque as a fraction of the torque limit, [-1, 1]
    (times 3 N m; pinned-model sign). Requests beyond [-1, 1] are saturated, and r_u
    charges them.

    One step holds the torque for ``action_repeat`` control ticks (250 Hz each).
    Episodes end (terminated) on a collision, when the support hook leaves its bar, or
    (``end_at_target``, the paper's setting) when ||q - q_F|| < Δq; they are truncated
    after ``episode_s``. ``info`` carries the
    reward terms (summed over the step's ticks; ``r_energy`` with an energy weight),
    ``collision``, ``reached``, ``elbow_work_j`` (signed, the step's), and ``is_success``
    (= reached); with a ``landing_reward``, also ``landed`` (the catch seated the hook; the
    term ``r_landed``) and ``support_seated`` (the support hook still seated after it).
    """

    metadata: dict[str, Any] = {"render_modes": []}  # noqa: RUF012 - gymnasium's convention

    def __init__(self, config: BFEnvConfig | None = None) -> None:
        self.config = config if config is not None else BFEnvConfig()
        self.swing = BFSwing(self.config.swing)
        self.torque_limit_nm = self.config.reward.torque_limit_nm
        high = np.array([math.pi, math.pi, OBS_VEL_BOUND_RAD_S, OBS_VEL_BOUND_RAD_S], np.float32)
        self.observation_space = gym.spaces.Box(-high, high, dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
        self._steps_per_episode = round(self.config.episode_s * self.config.swing.control_rate_hz)
        self._obs_low, self._obs_high = self.observation_space.low, self.observation_space.high
        self._steps = 0
        self._u_prev_nm = 0.0
        self._x = np.zeros(4)  # the pinned state after the last tick (or the start)
        self._state_rewards: dict[str, float] = {}

    def _observe(self, x: np.ndarray) -> np.ndarray:
        noisy = x + self.np_random.normal(0.0, self.config.obs_noise_std, size=4)
        return np.clip(noisy, self._obs_low, self._obs_high).astype(np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        x = self._x = self.swing.start(self.np_random)
        self._steps = 0
        self._u_prev_nm = 0.0
        self._state_rewards = self.potential_terms(x)
        return self._observe(x), {"x": x}

    def set_arrival_start_probability(self, probability: float) -> None:
        """The start-state curriculum's knob: how often ``reset`` starts above the target
        bar instead of after the release (``SwingConfig.arrival_start_probability``)."""
        self.swing.config = replace(self.swing.config, arrival_start_probability=probability)

    def potential_terms(
        self,
        x: np.ndarray,
        p: np.ndarray | None = None,
        terms: dict[str, float] | None = None,
    ) -> dict[str, float]:
        """Table III's per-state rewards in ``x``, times ``potential_scale``: what potential
        shaping pays the change of. ``p`` (the swing groove in ``x``) and ``terms`` (its
        ``state_rewards``) if the caller has them already."""
        if p is None:
            p = self.swing.swing_groove(x[:2])
        if terms is None:
            terms = state_rewards(p, x[:2], self.swing.geometry, self.config.reward)
        scaled = {key: self.config.potential_scale * value for key, value in terms.items()}
        if self.config.distance_potential_per_m > 0.0:
            scaled[DISTANCE_TERM] = (
                -self.config.distance_potential_per_m * self.target_bar_distance_m(p)
            )
        return scaled

    def target_bar_distance_m(self, p: np.ndarray) -> float:
        """The swing groove ``p``'s distance to the target bar, m."""
        return float(np.hypot(*(p - self.swing.geometry.p_front_m)))

    def _tick(self, u_requested_nm: float, u_prev_nm: float) -> tuple[dict[str, float], bool]:
        """One control tick at the held torque: its reward terms and whether it collided."""
        cfg = self.config
        u = min(max(u_requested_nm, -self.torque_limit_nm), self.torque_limit_nm)
        elbow_before_rad = self._x[1]
        self.swing.step(u)
        self._steps += 1
        x = self._x = self.swing.state()
        collided = self.swing.collided() or self.swing.support_lost()
        p = self.swing.swing_groove(x[:2])
        state = state_rewards(p, x[:2], self.swing.geometry, cfg.reward)
        terms = reward_terms(
            p,
            x[:2],
            x[3],
            u_requested_nm,
            u_prev_nm,
            collided,
            self.swing.geometry,
            cfg.reward,
            state=state,
        )
        if cfg.shaping == "potential":
            now = self.potential_terms(x, p, state)
            terms = {**terms, **potential_differences(now, self._state_rewards)}
            self._state_rewards = now
        elbow_step_rad = x[1] - elbow_before_rad
        terms["elbow_work_j"] = u * elbow_step_rad  # bookkeeping, popped before the sum
        if cfg.energy_weight_per_j > 0.0:
            terms["r_energy"] = elbow_work_penalty(u, elbow_step_rad, cfg.energy_weight_per_j)
        return terms, collided

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        cfg = self.config
        u_requested = float(np.asarray(action, dtype=float).reshape(-1)[0]) * self.torque_limit_nm
        totals: dict[str, float] = {}
        collided = reached = False
        for tick in range(cfg.action_repeat):
            u_prev = self._u_prev_nm if tick == 0 else u_requested  # r_udot: once per change
            terms, collided = self._tick(u_requested, u_prev)
            for key, value in terms.items():
                totals[key] = totals.get(key, 0.0) + value
            reached = terms["r_tar"] > 0.0
            if collided or reached or self._steps >= self._steps_per_episode:
                break
        self._u_prev_nm = u_requested
        x = self._x
        if collided and cfg.collision_per_tick_left > 0.0:
            ticks_left = max(self._steps_per_episode - self._steps, 0)
            totals["r_c_time_left"] = -cfg.collision_per_tick_left * ticks_left
        terminated = collided or (reached and cfg.end_at_target)
        landed = support_seated = False
        if reached and cfg.end_at_target and cfg.landing_reward > 0.0:
            landed = catch(self.swing)
            support_seated = self.swing.support_seated()
            totals["r_landed"] = landing_pay(
                cfg.landing_reward, landed, support_seated, cfg.landing_needs_seated_support
            )
        truncated = not terminated and self._steps >= self._steps_per_episode
        elbow_work_j = totals.pop("elbow_work_j")
        info = {
            "terms": totals,
            "collision": collided,
            "reached": reached,
            "x": x,
            "elbow_work_j": elbow_work_j,
        }
        if cfg.landing_reward > 0.0:
            info["landed"] = landed
            info["support_seated"] = support_seated
        if terminated or truncated:
            info["is_success"] = reached
        return self._observe(x), float(sum(totals.values())), terminated, truncated, info


def register() -> None:
    """Register ``AcroMonkBF-v0`` with Gymnasium (idempotent)."""
    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point=AcroMonkBFEnv)


register()
