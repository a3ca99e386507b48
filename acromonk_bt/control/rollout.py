"""Run a controller on the contact-free pinned model: a quick, exact-model check of tracking.

The plant is integrated with classic RK4, ``substeps`` steps per control period, the torque
held constant in between (zero-order hold, as on the robot).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acromonk_bt.control.base import Controller
from acromonk_bt.model import PinnedModel
from acromonk_bt.trajectory import Trajectory

DEFAULT_CONTROL_RATE_HZ = 300.0  # the paper's PD rate (Sec. IV-A)
DEFAULT_SUBSTEPS = 4  # 1.2 kHz RK4 at 300 Hz control


@dataclass(frozen=True, eq=False)
class Rollout:
    """States at the control ticks, ``x`` (M+1, 4) at ``time_s`` (M+1,), and the torque
    ``u_nm`` (M,) held over each tick's period."""

    time_s: np.ndarray
    x: np.ndarray
    u_nm: np.ndarray


def rk4_step(model: PinnedModel, x: np.ndarray, u_nm: float, dt_s: float) -> np.ndarray:
    """One classic Runge-Kutta step of the pinned dynamics with the torque held."""
    f = model.forward_dynamics
    k1 = f(x, u_nm)
    k2 = f(x + 0.5 * dt_s * k1, u_nm)
    k3 = f(x + 0.5 * dt_s * k2, u_nm)
    k4 = f(x + dt_s * k3, u_nm)
    return x + (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


def rollout(
    controller: Controller,
    model: PinnedModel,
    trajectory: Trajectory,
    x0: np.ndarray,
    duration_s: float | None = None,
    control_rate_hz: float = DEFAULT_CONTROL_RATE_HZ,
    substeps: int = DEFAULT_SUBSTEPS,
) -> Rollout:
    """Reset ``controller`` on ``trajectory`` and run it from ``x0`` for ``duration_s``
    (the plan's duration by default) on ``model``."""
    if control_rate_hz <= 0.0 or substeps < 1:
        raise ValueError(f"control_rate_hz = {control_rate_hz}, substeps = {substeps}")
    duration_s = trajectory.duration_s if duration_s is None else duration_s
    period_s = 1.0 / control_rate_hz
    n_ticks = max(round(duration_s / period_s), 1)
    dt_s = period_s / substeps
    controller.reset(trajectory)
    xs = np.empty((n_ticks + 1, 4))
    us = np.empty(n_ticks)
    x = np.asarray(x0, dtype=float).copy()
    xs[0] = x
    for i in range(n_ticks):
        u = controller.torque(i * period_s, x)
        for _ in range(substeps):
            x = rk4_step(model, x, u, dt_s)
        xs[i + 1] = x
        us[i] = u
    return Rollout(np.arange(n_ticks + 1) * period_s, xs, us)


@dataclass(frozen=True)
class TrackingErrors:
    """How a run followed its plan over [0, T] (the paper's Table IV metrics).

    RMS errors are per joint, then averaged over the two joints; ``elbow_work_j`` is the
    signed mechanical work of the elbow motor, the integral of u dq2 dt.
    """

    rms_position_rad: float
    rms_velocity_rad_s: float
    rms_torque_nm: float
    max_abs_torque_nm: float
    elbow_work_j: float


def tracking_errors(run: Rollout, trajectory: Trajectory) -> TrackingErrors:
    """Errors of ``run`` against ``trajectory`` at the control ticks up to the plan's end."""
    ticks = run.time_s[:-1]
    inside = ticks <= trajectory.duration_s + 1e-9
    t = ticks[inside]
    x = run.x[:-1][inside]
    u = run.u_nm[inside]
    x_ref = np.array([trajectory.state(float(ti)) for ti in t])
    u_ref = np.array([trajectory.input(float(ti)) for ti in t])
    rms = np.sqrt(np.mean((x - x_ref) ** 2, axis=0))
    period_s = float(run.time_s[1] - run.time_s[0])
    return TrackingErrors(
        rms_position_rad=float(rms[:2].mean()),
        rms_velocity_rad_s=float(rms[2:].mean()),
        rms_torque_nm=float(np.sqrt(np.mean((u - u_ref) ** 2))),
        max_abs_torque_nm=float(np.max(np.abs(u))),
        elbow_work_j=float(np.sum(u * x[:, 3]) * period_s),
    )
