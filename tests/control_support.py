"""Plans and checks shared by the tests of acromonk_bt.control (not a test module)."""

from __future__ import annotations

import numpy as np

from acromonk_bt.control.rollout import Rollout, rk4_step
from acromonk_bt.hooks import HookGeometry
from acromonk_bt.ladder import DEFAULT_BAR_RADIUS_M
from acromonk_bt.model import PinnedModel
from acromonk_bt.trajectory import Trajectory

# Paper Sec. III-B: the mean state at the BR -> BF hand-over and its trial spread.
X_BR0 = np.array([-0.63, -1.87, -0.63, 1.45])
SIGMA_BR0 = np.array([0.03, 0.03, 0.08, 0.11])
BACK_BAR_YZ = np.array([-0.34, 0.0])  # the paper's 0.34 m ladder, support bar at the origin
FRONT_BAR_YZ = np.array([0.34, 0.0])
# xf's neighbourhood, physically: the bar (radius 12 mm) touches the hook's outline (overall
# radius 35 mm, paper Sec. II-A) when the groove comes within 47 mm of the bar centre; the
# plans end with the groove 29 mm above it, moving down onto it.
CATCH_DISTANCE_M = DEFAULT_BAR_RADIUS_M + HookGeometry().overall_radius_m
CATCH_WINDOW_S = 0.1  # closest approach sought within T +- this


def feasible_plan(model: PinnedModel, x0, duration_s: float = 1.0) -> Trajectory:
    """An exactly feasible plan: the model driven open loop by a smooth torque, 1 kHz samples."""
    period_s, substeps = 1e-3, 4
    n = round(duration_s / period_s)
    times = np.arange(n + 1) * period_s
    inputs = 0.3 * np.sin(2.0 * np.pi * times / duration_s)
    states = np.empty((n + 1, 4))
    states[0] = x0
    for k in range(n):
        u_k, u_next = inputs[k], inputs[k + 1]
        x = states[k]
        for j in range(substeps):  # the plan's input is linear between samples
            u = u_k + (u_next - u_k) * (j + 0.5) / substeps
            x = rk4_step(model, x, u, period_s / substeps)
        states[k + 1] = x
    slopes = np.array([model.forward_dynamics(x, u) for x, u in zip(states, inputs, strict=True)])
    return Trajectory(times, states, inputs, slopes)


def swing_hook_distance_m(model: PinnedModel, x: np.ndarray, bar_yz: np.ndarray) -> float:
    """Distance from the swing hook's groove to a bar centre at state ``x``."""
    return float(np.linalg.norm(model.frame_position(model.swing_hook, x[:2]) - bar_yz))


def closest_approach_m(model: PinnedModel, run: Rollout, plan: Trajectory) -> float:
    """The swing hook's smallest distance to the front bar within T +- CATCH_WINDOW_S."""
    near_end = np.abs(run.time_s - plan.duration_s) <= CATCH_WINDOW_S
    return min(swing_hook_distance_m(model, x, FRONT_BAR_YZ) for x in run.x[near_end])


def br_initial_states(n_trials: int, seed: int = 0, mean: np.ndarray = X_BR0) -> np.ndarray:
    """``n_trials`` seeded draws of ``mean`` + N(0, diag(sigma_BR0^2)), shape (n, 4).

    ``mean``: the paper's x_BR0, or a plan's x0 (our plans start at the release state the
    simulation measures for their support).
    """
    return mean + np.random.default_rng(seed).normal(size=(n_trials, 4)) * SIGMA_BR0
