"""The BF reward of paper Table III, term by term (numpy only).

Positions are the swing hook's groove ``p`` = (y, z) in metres relative to the support
bar (the pinned model's origin), y forward along the ladder, z up. Two printed rows
contradict their own (+)/(-) labels, and the labels win here:

- r_sb and r_cb are labelled penalties but printed as ``+g(...)`` (g >= 0): they enter
  with a minus sign, penalising the hook's approach to the back and the support bar.
- r_tar is labelled a reward for reaching q_F within Δq, but ``H(||q - q_F|| - Δq)``
  pays for being *away* from it: the argument is reversed, ``H(Δq - ||q - q_F||)``.

``<d, n>`` in h is the scalar product of the vector ``p - p_bar`` with the separatrix
normal ``n``, as printed ([1.7, -1] below the target bar, [-1.7, 1] above it).

Changes that are not in the paper, each off by default (docs/rl.md measures them):
``potential_differences`` pays Table III's two per-state rewards (r_tb+, r_tc) as the change
of their value from one step to the next (potential-based shaping: hovering near the bar
pays nothing), ``elbow_work_penalty`` charges the elbow's mechanical work, and
``RewardConfig.elbow_vel_penalty_cap`` bounds r_vel per step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from acromonk_bt.ladder import Ladder
from acromonk_bt.model import PinnedModel

# The planner's bar radius (TrajoptConfig.bar_clearance_m, the authors' r_bar).
R_BAR_M = 0.01
BELOW_NORMAL = (1.7, -1.0)  # r_tb-: target bar approached from below (in front of the line)
ABOVE_NORMAL = (-1.7, 1.0)  # r_tb+: target bar approached from above (behind the line)
TARGET_TOLERANCE_RAD = 0.05  # Δq: episodes end this close to q_F
# Table III's rewards that pay for being in a state (not for an event): paid every step as
# printed, they make resting the hook against the target bar worth more than landing it
POTENTIAL_TERMS = ("r_tb_above", "r_tc")
SHAPINGS = ("table3", "potential")


def heaviside(value: float) -> float:
    """H(v) = 1 for v > 0, else 0."""
    return 1.0 if value > 0.0 else 0.0


def g(p: np.ndarray, p_bar: np.ndarray, d_max: float) -> float:
    """H(d_max - d) (d / d_max - 1)^2 with d = ||p - p_bar||: 1 at the bar, 0 beyond d_max."""
    d = math.hypot(float(p[0]) - float(p_bar[0]), float(p[1]) - float(p_bar[1]))
    return heaviside(d_max - d) * (d / d_max - 1.0) ** 2


def h(p: np.ndarray, p_bar: np.ndarray, d_max: float, n: tuple[float, float]) -> float:
    """g on the side of the line through ``p_bar`` that ``n`` points to, 0 on the other."""
    side = (float(p[0]) - float(p_bar[0])) * n[0] + (float(p[1]) - float(p_bar[1])) * n[1]
    return g(p, p_bar, d_max) if side > 0.0 else 0.0


@dataclass(frozen=True)
class RewardConfig:
    """Table III's weights and ranges (r_bar multiples as printed)."""

    r_bar_m: float = R_BAR_M
    collision: float = -20.0
    torque_limit_nm: float = 3.0
    elbow_vel_limit_rad_s: float = 6.0
    smooth_weight: float = 0.001
    target_reward: float = 30.0
    target_tolerance_rad: float = TARGET_TOLERANCE_RAD
    config_weight: float = 0.2
    # Not in the paper (None: as printed, unbounded): r_vel per step at most this. Squared
    # and paid at 250 Hz, an elbow spun to 20 rad/s costs 196 a tick, and ending the episode
    # in a collision (-20) becomes the cheapest thing a young policy can do.
    elbow_vel_penalty_cap: float | None = None


@dataclass(frozen=True)
class BFGeometry:
    """Where the bars and the target are for one BF swing, relative to the support bar."""

    p_back_m: np.ndarray  # (2,) back bar (y, z)
    p_front_m: np.ndarray  # (2,) target bar (y, z)
    q_target_rad: np.ndarray  # (2,) q_F: the swing hook's groove on the target bar

    @classmethod
    def from_ladder(cls, pinned: PinnedModel, ladder: Ladder, support_bar: int) -> BFGeometry:
        """Bars either side of ``support_bar``; q_F by inverse kinematics (elbow up, as F)."""
        origin = ladder.bar_yz(support_bar)
        back = ladder.bar_yz(support_bar - 1) - origin
        front = ladder.bar_yz(support_bar + 1) - origin
        q_target = pinned.inverse_kinematics(front, elbow_up=True)
        return cls(p_back_m=back, p_front_m=front, q_target_rad=np.asarray(q_target))


def reward_terms(
    p: np.ndarray,
    q: np.ndarray,
    dq2_rad_s: float,
    u_requested_nm: float,
    u_prev_nm: float,
    collided: bool,
    geometry: BFGeometry,
    config: RewardConfig | None = None,
    state: dict[str, float] | None = None,
) -> dict[str, float]:
    """Every Table III term at one step; the reward is their sum.

    Args:
        p: swing hook groove (y, z), m, relative to the support bar.
        q: [q1, q2], rad; ``dq2_rad_s`` the elbow rate.
        u_requested_nm: the torque the policy asked for (before saturation), for r_u.
        u_prev_nm: the previous step's requested torque, for r_udot.
        state: ``state_rewards(p, q, geometry, config)`` if the caller has it already.
    """
    c = config if config is not None else RewardConfig()
    r = c.r_bar_m
    over_u = abs(u_requested_nm) - c.torque_limit_nm
    over_v = abs(dq2_rad_s) - c.elbow_vel_limit_rad_s
    q_error = np.asarray(q, dtype=float) - geometry.q_target_rad
    front = geometry.p_front_m
    return {
        "r_c": c.collision if collided else 0.0,
        "r_sb": -g(p, geometry.p_back_m, 10 * r),
        "r_cb": -g(p, np.zeros(2), 17 * r),
        "r_tb_below": -5.0 * h(p, front, 15 * r, BELOW_NORMAL),
        **(state if state is not None else state_rewards(p, q, geometry, c)),
        "r_u": -heaviside(over_u) * over_u**2,
        "r_vel": -_capped(heaviside(over_v) * float(over_v) ** 2, c.elbow_vel_penalty_cap),
        "r_udot": -c.smooth_weight * abs(u_requested_nm - u_prev_nm),
        "r_tar": c.target_reward
        * heaviside(c.target_tolerance_rad - float(np.linalg.norm(q_error))),
    }


def _capped(penalty: float, cap: float | None) -> float:
    return penalty if cap is None else min(penalty, cap)


def state_rewards(
    p: np.ndarray, q: np.ndarray, geometry: BFGeometry, config: RewardConfig | None = None
) -> dict[str, float]:
    """Table III's ``POTENTIAL_TERMS`` in a state: r_tb+ (the groove near the target bar,
    above the separatrix) and r_tc (the configuration near q_F)."""
    c = config if config is not None else RewardConfig()
    q_error = np.asarray(q, dtype=float) - geometry.q_target_rad
    front, r = geometry.p_front_m, c.r_bar_m
    return {
        "r_tb_above": sum(h(p, front, k * r, ABOVE_NORMAL) for k in (30, 15, 10)),
        "r_tc": c.config_weight * float(np.exp(-0.5 * float(q_error @ q_error))),
    }


def potential_differences(terms: dict[str, float], previous: dict[str, float]) -> dict[str, float]:
    """Each of ``previous``'s terms (``state_rewards`` of the step before, or of the start)
    replaced by its change since then; the other terms as they are.

    Summed over an episode the shaped terms telescope to their value at the last step minus
    at the start: getting to the bar pays as much as before, staying there pays nothing."""
    return {**terms, **{key: terms[key] - previous[key] for key in previous}}


def elbow_work_penalty(u_nm: float, elbow_step_rad: float, weight_per_j: float) -> float:
    """-weight * |u * dq2|: the elbow's mechanical work in one step, J, charged both ways
    (Table IV's energy is its signed sum over the swing)."""
    return -weight_per_j * abs(u_nm * elbow_step_rad)


def landing_pay(
    reward: float, landed: bool, support_seated: bool, needs_seated_support: bool
) -> float:
    """The landing's pay-off (not in the paper): ``reward`` if the catch seated the swing
    hook and, when ``needs_seated_support``, the support hook is still seated too."""
    return reward if landed and (support_seated or not needs_seated_support) else 0.0
