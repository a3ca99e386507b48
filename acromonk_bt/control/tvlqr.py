"""Time-varying LQR along a planned swing: u = u*(t) - K(t) (x - x*(t)) (paper Sec. IV-B).

The error dynamics are linearized along the plan with the support's closed-form model
(``closed_form``: Pinocchio's ABA derivatives to ~1e-12), the differential Riccati equation
is integrated backward from Qf in its linear (Hamiltonian) form with fixed RK4 steps, and
K(t) = R^-1 B(t)^T S(t) is sampled on a uniform grid once per (model, plan, weights), so a
tick only interpolates. The schedules are kept in memory and on disk (``gain_store``: the
user's cache), so a mission's start does not solve again what an earlier run solved.
"""

from __future__ import annotations

import logging
import math
import time
import weakref
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from acromonk_bt.closed_form import ClosedFormPinned
from acromonk_bt.control import gain_store
from acromonk_bt.control.base import DEFAULT_TORQUE_LIMIT_NM, Controller
from acromonk_bt.control.schedule import (
    DEFAULT_SCHEDULE_PERIOD_S,
    Schedule,
    grid_times,
    plan_digest,
    sampled_plan,
)
from acromonk_bt.model import PinnedModel
from acromonk_bt.trajectory import Trajectory

log = logging.getLogger(__name__)

_CACHE_PER_MODEL = 16  # plans x weights kept per model; a mission uses a handful
# RK4 steps of at most 1 ms: K within 4e-7 of a tight adaptive solve on the ZF plan (SciPy's
# RK45 at rtol 1e-6, used before, within 1e-5); [X; Y] renormalised every 25 steps, so X
# stays well conditioned
_RICCATI_SOLVER = {"method": "hamiltonian-rk4", "max_step_s": 1e-3, "renormalise_steps": 25}


@dataclass(frozen=True)
class TVLQRWeights:
    """Diagonal cost weights on the error [q1, q2, dq1, dq2] and the elbow torque (paper BF)."""

    q_diag: tuple[float, float, float, float] = (0.01, 5.0, 0.01, 0.1)
    qf_diag: tuple[float, float, float, float] = (0.04, 20.0, 0.04, 0.4)
    r: float = 5.0

    def __post_init__(self) -> None:
        for name in ("q_diag", "qf_diag"):
            values = tuple(float(v) for v in getattr(self, name))
            if len(values) != 4 or not all(math.isfinite(v) and v >= 0.0 for v in values):
                raise ValueError(f"TVLQR {name} = {values}: needs 4 finite values >= 0")
            object.__setattr__(self, name, values)
        if not (math.isfinite(self.r) and self.r > 0.0):
            raise ValueError(f"TVLQR r = {self.r}: must be positive")


@dataclass(frozen=True, eq=False)
class TVLQRGains:
    """The gain schedule on ``times_s`` (M,): K (M, 4), cost-to-go S (M, 4, 4), and the plan."""

    times_s: np.ndarray
    k: np.ndarray
    s: np.ndarray
    x_ref: np.ndarray
    u_ref: np.ndarray
    setup_time_s: float


def compute_gains(
    model: PinnedModel,
    trajectory: Trajectory,
    weights: TVLQRWeights | None = None,
    period_s: float = DEFAULT_SCHEDULE_PERIOD_S,
) -> TVLQRGains:
    """Integrate -dS/dt = Q - S B R^-1 B^T S + S A + A^T S from S(T) = Qf back to 0.

    With S = Y X^-1 the equation is the linear system d[X; Y]/dtau = H [X; Y] in backward
    time tau, H = [[-A, B R^-1 B^T], [Q, A^T]]: each RK4 step is one 8x8 matrix built for
    all steps at once, so the sweep itself is one small product per step (start-up time:
    ~60 ms of CPU per 4 s plan, against ~0.7 s for SciPy's adaptive RK45 on the Riccati
    form with Pinocchio, and no SciPy import).
    """
    weights = weights if weights is not None else TVLQRWeights()
    start = time.perf_counter()
    times, x_ref, u_ref = sampled_plan(trajectory, period_s)
    substeps = max(1, math.ceil((times[1] - times[0]) / _RICCATI_SOLVER["max_step_s"] - 1e-9))
    knots = np.linspace(0.0, times[-1], (times.size - 1) * substeps + 1)
    dynamics = ClosedFormPinned(model)
    q, r_inv = np.diag(weights.q_diag), 1.0 / weights.r
    jacobian_knots = _acceleration_jacobians(dynamics, *trajectory.states_and_inputs(knots))
    middles = 0.5 * (knots[:-1] + knots[1:])
    jacobian_middles = _acceleration_jacobians(dynamics, *trajectory.states_and_inputs(middles))
    steps = _rk4_step_matrices(
        _hamiltonians(jacobian_knots, q, r_inv),
        _hamiltonians(jacobian_middles, q, r_inv),
        np.diff(knots),
    )
    xy = _sweep(steps, np.diag(weights.qf_diag), _RICCATI_SOLVER["renormalise_steps"])
    xy = xy[::substeps]
    s = np.linalg.solve(np.transpose(xy[:, :4], (0, 2, 1)), np.transpose(xy[:, 4:], (0, 2, 1)))
    s = 0.5 * (s + np.transpose(s, (0, 2, 1)))
    b = jacobian_knots[::substeps, 8:]  # (M, 2): B's non-zero rows, d ddq / du
    k = r_inv * np.einsum("mi,mij->mj", b, s[:, 2:, :])
    return TVLQRGains(times, k, s, x_ref, u_ref, time.perf_counter() - start)


def _acceleration_jacobians(
    dynamics: ClosedFormPinned, states: np.ndarray, inputs: np.ndarray
) -> np.ndarray:
    """(N, 10): per point d ddq1/dx (4), d ddq2/dx (4), d ddq1/du, d ddq2/du."""
    jacobian = dynamics.jacobian_and_accelerations
    return np.array(
        [
            (*row_1, *row_2, b_1, b_2)
            for (row_1, row_2, b_1, b_2, _, _) in (
                jacobian(*x, u) for x, u in zip(states.tolist(), inputs.tolist(), strict=True)
            )
        ]
    )


def _hamiltonians(jacobians: np.ndarray, q: np.ndarray, r_inv: float) -> np.ndarray:
    """(N, 8, 8): H = [[-A, B R^-1 B^T], [Q, A^T]] from ``_acceleration_jacobians`` rows."""
    n = jacobians.shape[0]
    a = np.zeros((n, 4, 4))
    a[:, 0, 2] = a[:, 1, 3] = 1.0
    a[:, 2:, :] = jacobians[:, :8].reshape(n, 2, 4)
    b = np.zeros((n, 4))
    b[:, 2:] = jacobians[:, 8:]
    h = np.zeros((n, 8, 8))
    h[:, :4, :4] = -a
    h[:, :4, 4:] = r_inv * b[:, :, None] * b[:, None, :]
    h[:, 4:, :4] = q
    h[:, 4:, 4:] = np.transpose(a, (0, 2, 1))
    return h


def _rk4_step_matrices(knots: np.ndarray, middles: np.ndarray, dt: np.ndarray) -> np.ndarray:
    """(N, 8, 8): the RK4 step of the linear system from knot k+1 back to knot k."""
    eye = np.eye(8)
    dt = dt[:, None, None]
    start, middle, end = knots[1:], middles, knots[:-1]
    k2 = middle @ (eye + 0.5 * dt * start)
    k3 = middle @ (eye + 0.5 * dt * k2)
    k4 = end @ (eye + dt * k3)
    return eye + dt / 6.0 * (start + 2.0 * k2 + 2.0 * k3 + k4)


def _sweep(steps: np.ndarray, s_final: np.ndarray, renormalise_steps: int) -> np.ndarray:
    """(N + 1, 8, 4): [X; Y] at every knot from [I; S(T)], rescaled to [I; Y X^-1] every
    ``renormalise_steps`` steps (S = Y X^-1 is unchanged by it)."""
    n = steps.shape[0]
    xy = np.empty((n + 1, 8, 4))
    xy[n, :4], xy[n, 4:] = np.eye(4), s_final
    current = xy[n]
    for i, k in enumerate(range(n - 1, -1, -1), start=1):
        np.matmul(steps[k], current, out=xy[k])
        current = xy[k]
        if i % renormalise_steps == 0:
            s = np.linalg.solve(current[:4].T, current[4:].T)
            current = np.concatenate([np.eye(4), 0.5 * (s + s.T)])
    return xy


_GAIN_CACHE: weakref.WeakKeyDictionary[PinnedModel, OrderedDict[tuple, TVLQRGains]] = (
    weakref.WeakKeyDictionary()
)


def cached_gains(
    model: PinnedModel, trajectory: Trajectory, weights: TVLQRWeights, period_s: float
) -> TVLQRGains:
    """``compute_gains`` memoized per model on (plan content, weights, period), LRU-bounded,
    and on disk (``gain_store``) across runs."""
    per_model = _GAIN_CACHE.setdefault(model, OrderedDict())
    digest = plan_digest(trajectory)
    key = (digest, weights, period_s)
    gains = per_model.get(key)
    if gains is not None:
        per_model.move_to_end(key)
        return gains
    start = time.perf_counter()
    file_key = gain_store.schedule_key(
        "tvlqr-gains-3",  # bump when compute_gains changes what it computes
        gain_store.model_digest(model),
        digest,
        repr((weights.q_diag, weights.qf_diag, weights.r)),
        repr(float(period_s)),
        repr(sorted(_RICCATI_SOLVER.items())),
    )
    stored = gain_store.load_schedule(file_key)
    if stored is not None and _matches_grid(stored["times_s"], trajectory, period_s):
        gains = TVLQRGains(**stored, setup_time_s=time.perf_counter() - start)
        log.info("TVLQR gains for %s from %s", model.support.value, gain_store.cache_dir())
    else:
        gains = compute_gains(model, trajectory, weights, period_s)
        log.info(
            "TVLQR gains for %s (%.2f s plan) in %.3f s",
            model.support.value,
            trajectory.duration_s,
            gains.setup_time_s,
        )
        gain_store.save_schedule(
            file_key,
            {
                "times_s": gains.times_s,
                "k": gains.k,
                "s": gains.s,
                "x_ref": gains.x_ref,
                "u_ref": gains.u_ref,
            },
        )
    per_model[key] = gains
    while len(per_model) > _CACHE_PER_MODEL:
        per_model.popitem(last=False)
    return gains


def _matches_grid(times_s: np.ndarray, trajectory: Trajectory, period_s: float) -> bool:
    expected = grid_times(trajectory.duration_s, period_s)
    return times_s.shape == expected.shape and bool(np.allclose(times_s, expected, atol=1e-12))


class TVLQRController(Controller):
    """TVLQR along the plan, for the support whose ``model`` it is given.

    Args:
        model: pinned dynamics of the support this controller serves (``RobotModel.pinned``).
        weights: Q, Qf, R; the paper's BF values by default.
        closest_point_window_s: if set, each tick uses the nominal sample nearest the
            measured state (Q-weighted distance) within this many seconds of the clock,
            shifted by the previous match (as the paper does for swings that start late or
            early); None indexes by the clock alone.
    """

    def __init__(
        self,
        model: PinnedModel,
        weights: TVLQRWeights | None = None,
        closest_point_window_s: float | None = None,
        torque_limit_nm: float = DEFAULT_TORQUE_LIMIT_NM,
        schedule_period_s: float = DEFAULT_SCHEDULE_PERIOD_S,
    ) -> None:
        super().__init__(torque_limit_nm)
        if closest_point_window_s is not None and not (
            math.isfinite(closest_point_window_s) and closest_point_window_s > 0.0
        ):
            raise ValueError(f"closest_point_window_s = {closest_point_window_s}: must be > 0")
        self.model = model
        self.weights = weights if weights is not None else TVLQRWeights()
        self.closest_point_window_s = closest_point_window_s
        self.schedule_period_s = schedule_period_s
        self.gains: TVLQRGains | None = None
        self.time_shift_s = 0.0  # plan time minus clock time of the last closest-point match
        self._schedule: Schedule | None = None
        self._distance_weights = np.asarray(self.weights.q_diag)

    def _prepare(self, trajectory: Trajectory | None) -> None:
        self.gains = cached_gains(self.model, trajectory, self.weights, self.schedule_period_s)
        g = self.gains
        self._schedule = Schedule(g.times_s, np.column_stack([g.x_ref, g.u_ref, g.k]))

    def _on_reset(self, trajectory: Trajectory | None) -> None:
        self.time_shift_s = 0.0

    def _compute(self, t_s: float, x: np.ndarray) -> float:
        if self.closest_point_window_s is None:
            row = self._schedule.at(t_s)
        else:
            row = self._schedule.row(self._closest_index(t_s, x))
        x1, x2, x3, x4 = x.tolist()
        return row[4] - (
            row[5] * (x1 - row[0])
            + row[6] * (x2 - row[1])
            + row[7] * (x3 - row[2])
            + row[8] * (x4 - row[3])
        )

    def _closest_index(self, t_s: float, x: np.ndarray) -> int:
        """Grid index of the nominal state nearest ``x`` around the (shifted) clock."""
        schedule = self._schedule
        centre = schedule.index(t_s + self.time_shift_s)
        half = max(round(self.closest_point_window_s / schedule.period_s), 1)
        lo, hi = max(centre - half, 0), min(centre + half + 1, schedule.times_s.size)
        error = self.gains.x_ref[lo:hi] - x
        k = lo + int(np.argmin((error * error) @ self._distance_weights))
        self.time_shift_s = float(schedule.times_s[k]) - t_s
        return k

    def desired(self, t_s: float) -> np.ndarray | None:
        """The nominal state the last tick tracked (the clock shifted by the closest match)."""
        if self.trajectory is None:
            return None
        return self.trajectory.state(t_s + self.time_shift_s)
