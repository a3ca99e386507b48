"""A planned swing: time, state and input, interpolated the way direct collocation made them.

The state is a cubic Hermite spline through the samples (positions use the velocity
columns as slopes, velocities the accelerations), the input is piecewise linear (first-order
hold), and both are held at their end values outside [0, T].
"""

from __future__ import annotations

import csv
import hashlib
import io
from bisect import bisect_right
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from acromonk_bt.atomic import atomic_write
from acromonk_bt.errors import UsageError
from acromonk_bt.user_cache import load_cached, save_cached

CSV_COLUMNS = ("time_s", "q1", "q2", "dq1", "dq2", "u_nm")
# The authors' files (Drake + SNOPT, resampled at ~1 kHz).
UPSTREAM_COLUMNS = ("time", "shoulder_pos", "elbow_pos", "shoulder_vel", "elbow_vel")
_TABLE_CACHE_VERSION = b"plan-table-1\n"  # part of the cache key: bump to drop old files


class InvalidTrajectoryError(ValueError):
    """A trajectory that no controller may follow (non-increasing time, NaN, wrong shape)."""


def _check(time_s: np.ndarray, x: np.ndarray, u_nm: np.ndarray, xdot: np.ndarray) -> None:
    if time_s.ndim != 1 or time_s.size < 2:
        raise InvalidTrajectoryError(f"time needs at least 2 samples, got shape {time_s.shape}")
    if x.ndim != 2 or x.shape[1] != 4:
        raise InvalidTrajectoryError(f"state must have 4 columns [q1, q2, dq1, dq2], got {x.shape}")
    if x.shape[0] != time_s.size or u_nm.shape != time_s.shape or xdot.shape != x.shape:
        raise InvalidTrajectoryError(
            f"{time_s.size} times but state {x.shape}, input {u_nm.shape}, slopes {xdot.shape}"
        )
    for name, values in (("time", time_s), ("state", x), ("input", u_nm), ("slope", xdot)):
        if not np.all(np.isfinite(values)):
            raise InvalidTrajectoryError(f"{name} contains NaN or inf")
    steps = np.diff(time_s)
    if np.any(steps <= 0.0):
        k = int(np.argmax(steps <= 0.0))
        raise InvalidTrajectoryError(
            f"time does not increase at sample {k + 1} ({time_s[k]:.6f} -> {time_s[k + 1]:.6f} s)"
        )


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Samples of a swing. ``x`` is (N, 4) = [q1, q2, dq1, dq2], ``u_nm`` (N,) the elbow torque.

    ``xdot`` (N, 4) are the spline slopes; by default dq for the positions and the
    finite-difference derivative of dq for the velocities. ``time_s`` is shifted to start
    at 0.
    """

    time_s: np.ndarray
    x: np.ndarray
    u_nm: np.ndarray
    xdot: np.ndarray | None = None

    def __post_init__(self) -> None:
        time_s = np.asarray(self.time_s, dtype=float)
        x = np.asarray(self.x, dtype=float)
        u = np.asarray(self.u_nm, dtype=float)
        if time_s.ndim == 1 and time_s.size >= 2 and x.ndim == 2 and x.shape[0] == time_s.size:
            time_s = time_s - time_s[0]
        if self.xdot is None and x.ndim == 2 and x.shape[1] == 4 and x.shape[0] == time_s.size:
            if time_s.size >= 2 and np.all(np.diff(time_s) > 0.0):
                ddq = np.gradient(x[:, 2:], time_s, axis=0)
            else:
                ddq = np.zeros_like(x[:, 2:])
            xdot = np.column_stack([x[:, 2:], ddq])
        else:
            xdot = np.asarray(self.xdot if self.xdot is not None else np.zeros_like(x), float)
        _check(time_s, x, u, xdot)
        for name, value in (("time_s", time_s), ("x", x), ("u_nm", u), ("xdot", xdot)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "_times", time_s.tolist())

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1])

    @property
    def x0(self) -> np.ndarray:
        return self.x[0].copy()

    @property
    def xf(self) -> np.ndarray:
        return self.x[-1].copy()

    def _segment(self, t_s: float) -> tuple[int, float]:
        """Index k of the segment [t_k, t_k+1] holding ``t_s`` (clamped) and its length."""
        k = min(max(bisect_right(self._times, t_s) - 1, 0), len(self._times) - 2)
        return k, self._times[k + 1] - self._times[k]

    def state(self, t_s: float) -> np.ndarray:
        """x*(t), shape (4,), cubic Hermite; held at x0 before 0 and at xf after T."""
        if t_s <= 0.0:
            return self.x[0].copy()
        if t_s >= self._times[-1]:
            return self.x[-1].copy()
        k, h = self._segment(t_s)
        s = (t_s - self._times[k]) / h
        s2, s3 = s * s, s * s * s
        h00, h10 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s
        h01, h11 = -2 * s3 + 3 * s2, s3 - s2
        # on floats: the same IEEE operations per element as numpy's, without its per-call
        # cost (four array expressions); the two rows' values only, never the whole table
        w10, w11 = h10 * h, h11 * h
        (x0, x1), (d0, d1) = self.x[k : k + 2].tolist(), self.xdot[k : k + 2].tolist()
        return np.array(
            [
                h00 * a + w10 * b + h01 * c + w11 * d
                for a, b, c, d in zip(x0, d0, x1, d1, strict=True)
            ]
        )

    def state_derivative(self, t_s: float) -> np.ndarray:
        """d/dt of the cubic Hermite state spline at ``t_s``, shape (4,); zero outside [0, T]."""
        if t_s <= 0.0 or t_s >= self._times[-1]:
            return np.zeros(4)
        k, h = self._segment(t_s)
        s = (t_s - self._times[k]) / h
        s2 = s * s
        d00, d10 = (6 * s2 - 6 * s) / h, 3 * s2 - 4 * s + 1
        d01, d11 = (-6 * s2 + 6 * s) / h, 3 * s2 - 2 * s
        return d00 * self.x[k] + d10 * self.xdot[k] + d01 * self.x[k + 1] + d11 * self.xdot[k + 1]

    def input(self, t_s: float) -> float:
        """u*(t), N m, linear between samples; held at its end values outside [0, T]."""
        if t_s <= 0.0:
            return float(self.u_nm[0])
        if t_s >= self._times[-1]:
            return float(self.u_nm[-1])
        k, h = self._segment(t_s)
        s = (t_s - self._times[k]) / h
        return float((1.0 - s) * self.u_nm[k] + s * self.u_nm[k + 1])

    def states_and_inputs(self, times_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``state`` (M, 4) and ``input`` (M,) at many times at once: the same formulas on
        arrays (a controller samples ~3000 times per plan at start-up)."""
        t = np.asarray(times_s, dtype=float)
        times = self.time_s
        k = np.clip(np.searchsorted(times, t, side="right") - 1, 0, times.size - 2)
        h = times[k + 1] - times[k]
        s = (t - times[k]) / h
        s2, s3 = s * s, s * s * s
        h00, h10 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s
        h01, h11 = -2 * s3 + 3 * s2, s3 - s2
        states = (
            h00[:, None] * self.x[k]
            + (h10 * h)[:, None] * self.xdot[k]
            + h01[:, None] * self.x[k + 1]
            + (h11 * h)[:, None] * self.xdot[k + 1]
        )
        inputs = (1.0 - s) * self.u_nm[k] + s * self.u_nm[k + 1]
        before, after = t <= 0.0, t >= self._times[-1]
        states[before], inputs[before] = self.x[0], self.u_nm[0]
        states[after], inputs[after] = self.x[-1], self.u_nm[-1]
        return states, inputs

    def resampled(self, rate_hz: float) -> Trajectory:
        """Samples every 1/rate_hz s from the splines (the last sample lands on T)."""
        n = max(round(self.duration_s * rate_hz), 1) + 1
        times = np.linspace(0.0, self.duration_s, n)
        states = np.array([self.state(t) for t in times])
        inputs = np.array([self.input(t) for t in times])
        return Trajectory(times, states, inputs)

    # files --------------------------------------------------------------------------------
    def to_csv(self, path: str | Path) -> None:
        """Write ``time_s, q1, q2, dq1, dq2, u_nm``; atomically (temp file, then rename)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        table = np.column_stack([self.time_s, self.x, self.u_nm])
        with atomic_write(path, newline="") as stream:
            stream.write(",".join(CSV_COLUMNS) + "\n")
            np.savetxt(stream, table, delimiter=",", fmt="%.17g")

    @classmethod
    def from_csv(cls, path: str | Path) -> Trajectory:
        """Read a file written by ``to_csv``."""
        table = _read_table(Path(path), CSV_COLUMNS)
        return _build(
            path,
            table["time_s"],
            np.column_stack([table["q1"], table["q2"], table["dq1"], table["dq2"]]),
            table["u_nm"],
            None,
        )

    @classmethod
    def from_upstream_csv(cls, path: str | Path) -> Trajectory:
        """Read the authors' format (``time, shoulder_pos, shoulder_vel, shoulder_acc, ...``)."""
        needed = (*UPSTREAM_COLUMNS, "shoulder_acc", "elbow_acc", "elbow_torque")
        table = _read_table(Path(path), needed)
        x = np.column_stack(
            [table["shoulder_pos"], table["elbow_pos"], table["shoulder_vel"], table["elbow_vel"]]
        )
        xdot = np.column_stack([x[:, 2], x[:, 3], table["shoulder_acc"], table["elbow_acc"]])
        return _build(path, table["time"], x, table["elbow_torque"], xdot)


def _read_table(path: Path, columns: tuple[str, ...]) -> dict[str, np.ndarray]:
    """Named float columns of a CSV file, with one-line errors naming the file."""
    if not path.is_file():
        raise UsageError(str(path), "no such trajectory file", "run `acromonk trajopt` to make it")
    with path.open(newline="") as stream:
        header = next(csv.reader(stream), None)
    if not header:
        raise UsageError(str(path), "empty file", "expected a header " + ",".join(columns))
    header = [h.strip() for h in header]
    missing = [c for c in columns if c not in header]
    if missing:
        raise UsageError(
            str(path), f"missing column(s) {', '.join(missing)}", "expected " + ",".join(columns)
        )
    data = _numbers(path)
    return {name: data[:, header.index(name)] for name in columns}


def _numbers(path: Path) -> np.ndarray:
    """The rows below the header as ``np.loadtxt`` reads them, kept in the user's cache
    (``plans/<key>.npz``, the key a hash of the file's bytes): a plan's ~26 000 numbers of
    17 digits take ~10-15 ms to parse, ~1 ms to hash and load. A cache file that is
    missing, unreadable or not this file's is ignored and rewritten."""
    raw = path.read_bytes()
    key = hashlib.sha256(_TABLE_CACHE_VERSION + raw).hexdigest()
    cached = load_cached("plans", key, _read_table_cache, "plan")
    if cached is not None:
        return cached
    try:
        data = np.loadtxt(io.StringIO(raw.decode("utf-8")), delimiter=",", skiprows=1, ndmin=2)
    except ValueError as exc:  # UnicodeDecodeError too
        raise UsageError(str(path), f"not numeric CSV ({exc})") from None
    save_cached("plans", key, {"table": data}, "plan")
    return data


def _read_table_cache(stored: np.lib.npyio.NpzFile) -> np.ndarray:
    table = stored["table"]
    if table.dtype != np.float64:
        raise ValueError(f"the table is {table.dtype}, not float64")
    return table


def _build(path, time_s, x, u, xdot) -> Trajectory:
    try:
        return Trajectory(time_s, x, u, xdot)
    except InvalidTrajectoryError as exc:
        raise UsageError(str(path), str(exc)) from None
