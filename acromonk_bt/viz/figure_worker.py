"""``joints.png`` drawn by a child process that imports matplotlib while the mission flies.

Importing matplotlib and making the figure's axes take ~0.4-0.6 s of a run's ~3 s, so a
simulated run starts the child with its mission loop: these happen on another core, and
after the loop only plotting the data and drawing are left (~0.25 s). The child reads one
job (the figure's data, pickled) from its stdin, writes the PNG atomically and exits; it
is in a session of its own, so the terminal's Ctrl-C reaches only the runner, which still
writes the figure of the interrupted run. A child that is gone before the job is sent
leaves the figure to this process (the same function, in-process).
"""

from __future__ import annotations

import contextlib
import math
import pickle
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

import acromonk_bt

if TYPE_CHECKING:
    from acromonk_bt.runner import RunResult

_PACKAGE_ROOT = str(Path(acromonk_bt.__file__).resolve().parents[1])
# the child imports the same acromonk_bt as this process (a checkout or an installation)
_CHILD = (
    f"import sys; sys.path.insert(0, {_PACKAGE_ROOT!r}); "
    "from acromonk_bt.viz.figure_worker import serve; serve()"
)


@dataclass(frozen=True)
class SwingSpan:
    """One swing on the figure's time axis (s from the first tick); ``end_s`` NaN: unfinished."""

    behavior: str
    start_s: float
    end_s: float
    success: bool


@dataclass(frozen=True)
class JointsData:
    """What ``joints.png`` shows of a run: the logged ticks (times from the first tick) and
    its swings; plain arrays, so that it can be sent to the figure's process."""

    time_s: np.ndarray
    x: np.ndarray
    x_des: np.ndarray
    u_cmd_nm: np.ndarray
    elbow_torque_nm: np.ndarray
    u_des_nm: np.ndarray
    swings: tuple[SwingSpan, ...]
    outcome: str  # "success (mission complete)"

    @classmethod
    def of(cls, result: RunResult) -> JointsData:
        log, n = result.log, result.log.n
        t0 = float(log.time_s[0]) if n else 0.0
        return cls(
            time_s=log.time_s[:n] - t0,
            x=log.x[:n].copy(),
            x_des=log.x_des[:n].copy(),
            u_cmd_nm=log.u_cmd_nm[:n].copy(),
            elbow_torque_nm=log.elbow_torque_nm[:n].copy(),
            u_des_nm=log.u_des_nm[:n].copy(),
            swings=tuple(
                SwingSpan(
                    r.behavior,
                    r.start_time_s - t0,
                    math.nan if math.isnan(r.end_time_s) else r.end_time_s - t0,
                    r.success,
                )
                for r in result.swings
            ),
            outcome=f"{result.outcome.value} ({result.message})",
        )


@dataclass(frozen=True)
class _Job:
    data: JointsData
    path: Path
    title: str


class FigureError(RuntimeError):
    """The figure's process could not write the figure; the message says why."""


class FigureWorker:
    """The child process that will draw ``joints.png``; ``write`` hands it the run."""

    def __init__(self) -> None:
        self._process: subprocess.Popen[bytes] | None = None
        # no interpreter to start (an embedded Python): the figure is drawn in-process
        with contextlib.suppress(OSError):
            self._process = subprocess.Popen(
                [sys.executable, "-c", _CHILD],
                stdin=subprocess.PIPE,
                stderr=subprocess.PIPE,
                start_new_session=True,
            )

    def write(self, data: JointsData, path: Path, title: str = "") -> None:
        """Draw ``data`` into ``path`` (PNG, atomically) and wait until it is written."""
        process, self._process = self._process, None
        if process is None or process.poll() is not None:
            _draw_here(data, path, title)
            return
        job = pickle.dumps(_Job(data, path, title), protocol=pickle.HIGHEST_PROTOCOL)
        try:
            _, err = process.communicate(job)
        except BaseException:  # Ctrl-C while waiting: leave no child behind
            process.kill()
            process.wait()
            raise
        message = err.decode(errors="replace").strip()
        if process.returncode != 0:
            last = message.splitlines()[-1] if message else ""
            raise FigureError(last or f"the figure's process ended with {process.returncode}")
        if message:  # matplotlib's own warnings, as an in-process figure would print them
            print(message, file=sys.stderr)

    def close(self) -> None:
        """End the child without a figure (the run ended before it had one): it writes
        nothing until it has a job, so it is stopped, not waited for. Idempotent."""
        process, self._process = self._process, None
        if process is not None:
            process.kill()
            process.communicate()


def _draw_here(data: JointsData, path: Path, title: str) -> None:
    from acromonk_bt.viz.figures import write_joints_png

    write_joints_png(data, path, title)


def serve() -> None:
    """The child: import matplotlib and make the figure's axes, read one job from stdin,
    write its figure; no job (an empty stdin), no figure. Errors are one line on stderr
    and exit 1."""
    from acromonk_bt.viz.figures import joints_axes, write_joints_png

    prepared = joints_axes()
    payload = sys.stdin.buffer.read()
    if not payload:
        return
    try:
        job = pickle.loads(payload)
        write_joints_png(job.data, job.path, job.title, prepared)
    except Exception as exc:  # reported by the parent, FigureWorker.write
        print(f"{type(exc).__name__}: {exc}", file=sys.stderr)
        sys.exit(1)
