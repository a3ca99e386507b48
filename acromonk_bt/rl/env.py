"""``AcroMonkBF-v0``: the BF swing in the MuJoCo contact scene as a Gymnasium env (paper
Sec. III-C2). Needs the ``[rl]`` extra; nothing outside ``acromonk_bt.rl`` imports it."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np

from acromonk_bt.control.rl_policy import PAPER_EPISODE_S
from acromonk_bt.rl.episode import BFSwing, SwingConfig
from acromonk_bt.rl.landing import catch
from acromonk_bt.rl.reward import RewardConfig, reward_terms

ENV_ID = "AcroMonkBF-v0"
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

    Episodes end (terminated) on a collision, when the support hook leaves its bar, or
    (``end_at_target``, the paper's setting) when ||q - q_F|| < Δq; they are truncated
    after ``episode_s``. ``info`` carries the
    reward terms, ``collision``, ``reached`` and ``is_success`` (= reached); with a
    ``landing_reward``, also ``landed`` (the catch seated the hook; the term ``r_landed``).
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
        self._steps = 0
        self._u_prev_nm = 0.0

    def _observe(self, x: np.ndarray) -> np.ndarray:
        noisy = x + self.np_random.normal(0.0, self.config.obs_noise_std, size=4)
        high = self.observation_space.high
        return np.clip(noisy, -high, high).astype(np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        x = self.swing.start(self.np_random)
        self._steps = 0
        self._u_prev_nm = 0.0
        return self._observe(x), {"x": x}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        u_requested = float(np.asarray(action, dtype=float).reshape(-1)[0]) * self.torque_limit_nm
        u = min(max(u_requested, -self.torque_limit_nm), self.torque_limit_nm)
        self.swing.step(u)
        self._steps += 1
        x = self.swing.state()
        collided = self.swing.collided() or self.swing.support_lost()
        terms = reward_terms(
            self.swing.swing_groove(x[:2]),
            x[:2],
            x[3],
            u_requested,
            self._u_prev_nm,
            collided,
            self.swing.geometry,
            self.config.reward,
        )
        self._u_prev_nm = u_requested
        reached = terms["r_tar"] > 0.0
        terminated = collided or (reached and self.config.end_at_target)
        landed = False
        if reached and self.config.end_at_target and self.config.landing_reward > 0.0:
            landed = catch(self.swing)
            terms["r_landed"] = self.config.landing_reward if landed else 0.0
        truncated = not terminated and self._steps >= self._steps_per_episode
        info = {"terms": terms, "collision": collided, "reached": reached, "x": x}
        if self.config.landing_reward > 0.0:
            info["landed"] = landed
        if terminated or truncated:
            info["is_success"] = reached
        return self._observe(x), float(sum(terms.values())), terminated, truncated, info


def register() -> None:
    """Register ``AcroMonkBF-v0`` with Gymnasium (idempotent)."""
    if ENV_ID not in gym.registry:
        gym.register(id=ENV_ID, entry_point=AcroMonkBFEnv)


register()
