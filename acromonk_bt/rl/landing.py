"""Does a BF controller land? Seeded single-BF trials in the contact sim (numpy only):
back release, the controller until it reaches q_F or ``max_swing_s`` pass, then the paper's
front catch; a landing is the swing hook seated on the target bar (ground truth, evaluation
only). Plan trackers (PD, TVLQR) run on the same episodes given their ``plan``, so all
controllers are compared on one judge.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acromonk_bt.control.base import Controller
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import make_controller
from acromonk_bt.control.rl_policy import PAPER_EPISODE_S
from acromonk_bt.rl.episode import BFSwing
from acromonk_bt.rl.reward import TARGET_TOLERANCE_RAD
from acromonk_bt.trajectory import Trajectory

PLAN_TRACKER_MAX_SWING_S = 5.0  # past the shipped BF plans' 1.874 / 1.880 s and their hold


@dataclass(frozen=True)
class LandingResult:
    """One trial: the outcome and the swing's signed elbow work (Table IV's energy)."""

    landed: bool
    collided: bool
    # after the catch the old support hook is still seated on its bar: a hook knocked beside
    # its groove makes the next back release of a mission jerk the elbow (docs/rl.md)
    support_seated: bool
    swing_s: float
    energy_j: float
    closest_rad: float  # min over the swing of ||q - q_F||
    x_start: np.ndarray


def landing_trial(
    controller: Controller,
    swing: BFSwing,
    seed: int,
    obs_noise_std: float = 0.025,
    max_swing_s: float = PAPER_EPISODE_S,
    plan: Trajectory | None = None,
) -> LandingResult:
    """One seeded BF: the controller (reset with ``plan``) sees the true state plus
    N(0, ``obs_noise_std``) for up to ``max_swing_s``."""
    rng = np.random.default_rng(seed)
    x = swing.start(rng)
    x_start = x.copy()
    controller.reset(plan)
    period_s = swing.backend.control_period_s
    t_s, energy_j, collided = 0.0, 0.0, False
    target = swing.geometry.q_target_rad
    closest = float(np.linalg.norm(x[:2] - target))
    while t_s < max_swing_s - 1e-9 and closest >= TARGET_TOLERANCE_RAD:
        u = controller.torque(t_s, x + rng.normal(0.0, obs_noise_std, 4))
        swing.step(u)
        x_next = swing.state()
        energy_j += u * (x_next[1] - x[1])
        x, t_s = x_next, t_s + period_s
        closest = min(closest, float(np.linalg.norm(x[:2] - target)))
        if swing.support_lost() or swing.collided():
            collided = True
            break
    landed = catch(swing)
    seated = swing.support_seated()
    return LandingResult(landed, collided, seated, t_s, float(energy_j), closest, x_start)


def catch(swing: BFSwing) -> bool:
    """The paper's front catch after the swing, then rest: is the swing hook seated?"""
    swing.catch()
    return swing.landed()


def landing_trials(
    controller: Controller,
    swing: BFSwing,
    seeds: range,
    obs_noise_std: float = 0.025,
    max_swing_s: float = PAPER_EPISODE_S,
    plan: Trajectory | None = None,
) -> list[LandingResult]:
    """``landing_trial`` for each seed."""
    return [landing_trial(controller, swing, s, obs_noise_std, max_swing_s, plan) for s in seeds]


def plan_tracker(name: str, swing: BFSwing) -> tuple[Controller, Trajectory]:
    """A plan tracker ("tvlqr", "pd") for ``swing``'s support and the shipped BF plan."""
    support = swing.config.support
    return make_controller(name, swing.backend.scene.robot, support), load_plan("BF", support)


@dataclass(frozen=True)
class LandingSummary:
    """What a set of trials did: counts, and the means over the landed swings."""

    trials: int
    landed: int
    support_seated: int  # of the landed
    collided: int
    energy_landed_j: float  # Table IV's energy per landed swing (nan: none landed)
    swing_s_landed: float  # swing time to q_F (or the limit), mean over the landed
    energy_all_j: float
    closest_median_rad: float

    @classmethod
    def of(cls, results: list[LandingResult]) -> LandingSummary:
        landed = [r for r in results if r.landed]
        return cls(
            trials=len(results),
            landed=len(landed),
            support_seated=sum(r.support_seated for r in landed),
            collided=sum(r.collided for r in results),
            energy_landed_j=float(np.mean([r.energy_j for r in landed])) if landed else np.nan,
            swing_s_landed=float(np.mean([r.swing_s for r in landed])) if landed else np.nan,
            energy_all_j=float(np.mean([r.energy_j for r in results])),
            closest_median_rad=float(np.median([r.closest_rad for r in results])),
        )
