"""Plans and checks shared by the tests of acromonk_bt.control (not a test module)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from acromonk_bt.control.rollout import rk4_step
from acromonk_bt.model import PinnedModel, Support
from acromonk_bt.resources import resource_path
from acromonk_bt.trajectory import Trajectory

# Paper Sec. III-B: the mean state at the BR -> BF hand-over and its trial spread.
X_BR0 = np.array([-0.63, -1.87, -0.63, 1.45])
SIGMA_BR0 = np.array([0.03, 0.03, 0.08, 0.11])
FRONT_BAR_YZ = np.array([0.34, 0.0])  # the paper's 0.34 m ladder, support bar at the origin
# The hook's overall radius (paper Sec. II-A): a bar closer than this to the groove is
# inside the hook's mouth region, which its passive dynamics funnels into the groove.
HOOK_REACH_M = 0.035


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


def own_plan_path(behavior: str, support: Support) -> Path:
    return resource_path("trajectories", f"{behavior}.{support.value}.csv")


def bf_plan(support: Support, request: pytest.FixtureRequest) -> Trajectory:
    """Our shipped BF plan for ``support``; before it exists, the authors' (hook_1 only,
    through the ``upstream_dir`` fixture, which skips when the reference data is absent)."""
    path = own_plan_path("BF", support)
    if path.is_file():
        return Trajectory.from_csv(path)
    if support is not Support.HOOK_1:
        pytest.skip(f"{path.name} not generated yet (issue 4)")
    upstream = request.getfixturevalue("upstream_dir")
    return Trajectory.from_upstream_csv(upstream / "trajectories" / "BF_traj.csv")


def swing_hook_distance_m(model: PinnedModel, x: np.ndarray, bar_yz: np.ndarray) -> float:
    """Distance from the swing hook's groove to a bar centre at state ``x``."""
    return float(np.linalg.norm(model.frame_position(model.swing_hook, x[:2]) - bar_yz))
