"""Time-varying LQR along a planned swing: u = u*(t) - K(t) (x - x*(t)) (paper Sec. IV-B).

The error dynamics are linearized along the plan with the support's Pinocchio model (ABA
derivatives), the differential Riccati equation is integrated backward from Qf with SciPy,
and K(t) = R^-1 B(t)^T S(t) is sampled on a uniform grid once per (model, plan, weights),
so a tick only interpolates. The schedules are kept in memory
and on disk (``gain_store``: the user's cache), so a mission's start does not solve again
what an earlier run solved.
"""

from __future__ import annotations

import logging
import math
import time
import weakref
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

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
_RICCATI_SOLVER = {"method": "RK45", "rtol": 1e-6, "atol": 1e-8}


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
    """Integrate -dS/dt = Q - S B R^-1 B^T S + S A + A^T S from S(T) = Qf back to 0."""
    from scipy.integrate import solve_ivp  # ~1 s to import: only when a plan is solved

    weights = weights if weights is not None else TVLQRWeights()
    start = time.perf_counter()
    q = np.diag(weights.q_diag)
    r_inv = 1.0 / weights.r

    def riccati(t_s: float, s_flat: np.ndarray) -> np.ndarray:
        a, b = model.linearize(trajectory.state(t_s), trajectory.input(t_s))
        s = s_flat.reshape(4, 4)
        sb = s @ b
        ds = -(q - r_inv * (sb @ sb.T) + s @ a + a.T @ s)
        return (0.5 * (ds + ds.T)).ravel()

    duration = trajectory.duration_s
    solution = solve_ivp(
        riccati,
        (duration, 0.0),
        np.diag(weights.qf_diag).ravel(),
        dense_output=True,
        **_RICCATI_SOLVER,
    )
    if not solution.success:
        raise RuntimeError(f"Riccati integration failed: {solution.message}")
    times, x_ref, u_ref = sampled_plan(trajectory, period_s)
    s_grid = solution.sol(times).T.reshape(-1, 4, 4)
    k = np.empty((times.size, 4))
    for i, (x_i, u_i) in enumerate(zip(x_ref, u_ref, strict=True)):
        _, b = model.linearize(x_i, u_i)
        k[i] = r_inv * (b.T @ s_grid[i])[0]
    return TVLQRGains(times, k, s_grid, x_ref, u_ref, time.perf_counter() - start)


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
        "tvlqr-gains-2",  # bump when compute_gains changes what it computes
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
