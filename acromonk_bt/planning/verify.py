"""How far a planned swing is from its constraints and from physics, on the 1 kHz samples.

Independent of the optimizer: the numbers use Pinocchio (``PinnedModel``), not adam.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from acromonk_bt.hook_shell import shell_gap_m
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
    # max over segments of that residual over its interpolation bound (residual_bound): <= 1
    residual_to_bound_ratio: tuple[float, float, float, float]
    rk4_final_error: tuple[float, float, float, float]  # open-loop x(T) - xf, rad and rad/s
    # the swing hook's shell to the nearer bar surface (< 0: inside it); None: not checked
    min_shell_gap_m: float | None = None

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


def residual_bound(
    splines: Trajectory, pinned: PinnedModel, points_per_segment: int = 200
) -> tuple[np.ndarray, np.ndarray]:
    """Per segment and component: max |r|, r = d/dt x_spline - f(x_spline, u), and its bound.

    Within a segment u is linear and the state a cubic, so d/dt x_spline is a quadratic
    equal to g(t) = f(x_spline(t), u(t)) at both knots (their slopes) and at the midpoint
    (the collocation condition). The interpolation remainder then bounds
    |r(t)| <= max|g'''| |(t - t_k)(t - t_c)(t - t_k+1)| / 6 <= max|g'''| h^3 sqrt(3) / 216,
    with g''' from third differences. Returns two (N-1, 4) arrays.
    """
    times = splines.time_s
    residual = np.zeros((len(times) - 1, 4))
    bound = np.zeros_like(residual)
    for k in range(len(times) - 1):
        t = np.linspace(times[k], times[k + 1], points_per_segment + 1)[1:-1]
        g = np.array([pinned.f(splines.state(ti), splines.input(ti)) for ti in t])
        dx = np.array([splines.state_derivative(ti) for ti in t])
        residual[k] = np.max(np.abs(dx - g), axis=0)
        g3 = np.diff(g, n=3, axis=0) / (t[1] - t[0]) ** 3
        h = times[k + 1] - times[k]
        bound[k] = np.max(np.abs(g3), axis=0) * h**3 * np.sqrt(3.0) / 216.0
    return residual, bound


def check_plan(
    splines: Trajectory,
    config: TrajoptConfig,
    pinned: PinnedModel,
    bars_yz: np.ndarray,
    rate_hz: float = SAMPLE_RATE_HZ,
    shell_rest_yz: np.ndarray | None = None,
    bar_radius_m: float = 0.0,
) -> PlanCheck:
    """Limits, clearance and dynamics residual along ``splines`` sampled at ``rate_hz``;
    with ``shell_rest_yz`` (hook_shell) also the hook shell's gap to the bars.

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
    per_segment, bound = residual_bound(splines, pinned)
    rollout = rk4_open_loop(pinned, splines, rate_hz)
    shell_m = None
    if shell_rest_yz is not None:
        shell_m = min(
            shell_gap_m(pinned, x, shell_rest_yz, np.asarray(bar), bar_radius_m)
            for x in samples.x
            for bar in bars_yz
        )
    return PlanCheck(
        peak_torque_nm=float(np.max(np.abs(samples.u_nm))),
        max_state_limit_ratio=float(np.max(np.abs(samples.x) / x_lim)),
        min_bar_distance_m=float(np.min(distance)),
        max_dynamics_residual=tuple(float(v) for v in np.max(np.abs(residual), axis=0)),
        residual_to_bound_ratio=tuple(float(v) for v in np.max(per_segment / bound, axis=0)),
        rk4_final_error=tuple(float(v) for v in rollout[-1] - splines.xf),
        min_shell_gap_m=shell_m,
    )
