"""How far a planned swing is from its constraints and from physics, on the 1 kHz samples.

Independent of the optimizer: the numbers use Pinocchio (``PinnedModel``), not adam.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from acromonk_bt.model import PinnedModel
from acromonk_bt.planning.config import TrajoptConfig
from acromonk_bt.trajectory import Trajectory

SAMPLE_RATE_HZ = 1000.0


@dataclass(frozen=True)
class PlanCheck:
    """Worst cases over the samples of a plan; ratios <= 1 are within the limits."""

    peak_torque_nm: float
    max_state_limit_ratio: float  # max over samples and components of |x_i| / x_lim_i
    min_bar_distance_m: float  # swing hook groove to the nearer of the two bar centres
    max_dynamics_residual: tuple[float, float, float, float]  # |d/dt x_spline - f(x, u)|
    rk4_final_error: tuple[float, float, float, float]  # open-loop x(T) - xf, rad and rad/s

    def to_dict(self) -> dict[str, float | list[float]]:
        return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}


def rk4_open_loop(
    pinned: PinnedModel, trajectory: Trajectory, rate_hz: float = SAMPLE_RATE_HZ
) -> np.ndarray:
    """Integrate f from x0 under the plan's input (first-order hold) by RK4; states (M+1, 4)."""
    n = max(round(trajectory.duration_s * rate_hz), 1)
    dt = trajectory.duration_s / n
    x = trajectory.x0
    states = [x]
    for k in range(n):
        t = k * dt
        u0, um, u1 = (trajectory.input(t + s * dt) for s in (0.0, 0.5, 1.0))
        k1 = pinned.f(x, u0)
        k2 = pinned.f(x + 0.5 * dt * k1, um)
        k3 = pinned.f(x + 0.5 * dt * k2, um)
        k4 = pinned.f(x + dt * k3, u1)
        x = x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        states.append(x)
    return np.array(states)


def check_plan(
    splines: Trajectory,
    config: TrajoptConfig,
    pinned: PinnedModel,
    bars_yz: np.ndarray,
    rate_hz: float = SAMPLE_RATE_HZ,
) -> PlanCheck:
    """Limits, clearance and dynamics residual along ``splines`` sampled at ``rate_hz``.

    ``splines`` must carry the collocation knot slopes (``CollocationSolution.trajectory()``)
    so that the residual measures the plan, not a re-fit.
    """
    samples = splines.resampled(rate_hz)
    x_lim = np.asarray(config.state_limit)
    hook = np.array([pinned.frame_position(pinned.swing_hook, x[:2]) for x in samples.x])
    distance = np.min([np.linalg.norm(hook - np.asarray(bar), axis=1) for bar in bars_yz], axis=0)
    residual = np.array(
        [
            splines.state_derivative(t) - pinned.f(splines.state(t), splines.input(t))
            for t in samples.time_s[1:-1]
        ]
    )
    rollout = rk4_open_loop(pinned, splines, rate_hz)
    return PlanCheck(
        peak_torque_nm=float(np.max(np.abs(samples.u_nm))),
        max_state_limit_ratio=float(np.max(np.abs(samples.x) / x_lim)),
        min_bar_distance_m=float(np.min(distance)),
        max_dynamics_residual=tuple(float(v) for v in np.max(np.abs(residual), axis=0)),
        rk4_final_error=tuple(float(v) for v in rollout[-1] - splines.xf),
    )
