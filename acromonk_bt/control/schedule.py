"""A plan's columns on a uniform time grid, so a control tick interpolates in O(1) plain floats.

Controllers sample what they need (nominal state, input, gains) once at ``reset`` and read
it back every tick without bisection or numpy temporaries (a tick must take microseconds).
"""

from __future__ import annotations

import hashlib
import math
from collections import OrderedDict

import numpy as np

from acromonk_bt.trajectory import Trajectory

DEFAULT_SCHEDULE_PERIOD_S = 1e-3  # linear interpolation error ~ period^2/8 * |x''|: negligible
_SAMPLED_CACHE_SIZE = 32  # plans x periods; a mission flies a handful of plans


def grid_times(duration_s: float, period_s: float) -> np.ndarray:
    """Times 0..duration_s with a step of at most ``period_s``, both ends included."""
    if not (math.isfinite(period_s) and period_s > 0.0):
        raise ValueError(f"schedule period {period_s} s: must be positive")
    n = max(math.ceil(duration_s / period_s - 1e-9), 1) + 1
    return np.linspace(0.0, duration_s, n)


def sample_plan(trajectory: Trajectory, times_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """x*(t) (M, 4) from the trajectory's Hermite spline and u*(t) (M,) at ``times_s``."""
    return trajectory.states_and_inputs(times_s)


def plan_digest(trajectory: Trajectory) -> str:
    """Content hash of a plan, so a plan loaded again from its file finds its caches."""
    h = hashlib.sha1()
    for values in (trajectory.time_s, trajectory.x, trajectory.u_nm, trajectory.xdot):
        h.update(np.ascontiguousarray(values).tobytes())
    return h.hexdigest()


_SAMPLED: OrderedDict[tuple[str, float], tuple[np.ndarray, np.ndarray, np.ndarray]] = OrderedDict()


def sampled_plan(
    trajectory: Trajectory, period_s: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(times (M,), x* (M, 4), u* (M,)) on the uniform grid; memoized on the plan's content
    (read-only arrays), so a controller's ``reset`` costs ~1 ms after the first."""
    key = (plan_digest(trajectory), float(period_s))
    entry = _SAMPLED.get(key)
    if entry is None:
        times = grid_times(trajectory.duration_s, period_s)
        states, inputs = sample_plan(trajectory, times)
        for values in (times, states, inputs):
            values.setflags(write=False)
        entry = _SAMPLED[key] = (times, states, inputs)
        while len(_SAMPLED) > _SAMPLED_CACHE_SIZE:
            _SAMPLED.popitem(last=False)
    else:
        _SAMPLED.move_to_end(key)
    return entry


class Schedule:
    """Rows of values at ``times_s = linspace(0, T, M)``; ``at(t)`` interpolates linearly.

    Outside [0, T] the end rows are held, like ``Trajectory`` holds its end samples.
    """

    def __init__(self, times_s: np.ndarray, values: np.ndarray) -> None:
        times_s = np.asarray(times_s, dtype=float)
        values = np.asarray(values, dtype=float)
        if times_s.ndim != 1 or times_s.size < 2 or values.shape[0] != times_s.size:
            raise ValueError(f"schedule needs M >= 2 times and M rows, got {values.shape}")
        steps = np.diff(times_s)
        if not np.allclose(steps, steps[0], rtol=1e-9, atol=1e-12) or times_s[0] != 0.0:
            raise ValueError("schedule times must be uniform and start at 0")
        self.times_s = times_s
        self.values = values
        self.period_s = float(steps[0])
        self._rate_hz = 1.0 / self.period_s
        self._rows = values.reshape(times_s.size, -1).tolist()
        self._last = times_s.size - 1

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1])

    def index(self, t_s: float) -> int:
        """The grid index nearest ``t_s``, clamped to [0, M-1]."""
        return min(max(round(t_s * self._rate_hz), 0), self._last)

    def at(self, t_s: float) -> list[float]:
        """The row at ``t_s``, linearly interpolated (a new list of floats)."""
        s = t_s * self._rate_hz
        if s <= 0.0:
            return list(self._rows[0])
        k = int(s)
        if k >= self._last:
            return list(self._rows[self._last])
        a = s - k
        r0, r1 = self._rows[k], self._rows[k + 1]
        return [v0 + a * (v1 - v0) for v0, v1 in zip(r0, r1, strict=True)]

    def row(self, k: int) -> list[float]:
        """Row ``k`` of the grid, as stored."""
        return self._rows[k]
