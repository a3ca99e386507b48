"""Sim-to-real identification: replay a robot log's torques in the contact scene and fit the
hook-on-bar and elbow damping with SciPy's SHGO (paper Sec. IV-C: about 0.044 and 0.06).

The replay starts from the log's state at the swing's first sample (velocities from a
quadratic fit over the first samples: the IMU's rate is noisy) hanging from hook_1, and
applies the measured elbow torque, held between samples, at the sim's control rate.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import yaml
from scipy.optimize import shgo

from acromonk_bt.atomic import atomic_write
from acromonk_bt.backend import InitialCondition
from acromonk_bt.errors import UsageError
from acromonk_bt.eval.logs import RunLog
from acromonk_bt.model import ELBOW_JOINT, Support
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig

VEL_WEIGHT_S = 0.1  # cost = RMS pos error (rad) + 0.1 s * RMS vel error (rad/s)
_FIT_SAMPLES = 10  # ~33 ms of a 300 Hz log for the initial velocities


@dataclass(frozen=True)
class Damping:
    """Viscous losses, N m s/rad: the seated hook on its bar, and the elbow motor."""

    hook_bar_nms_rad: float
    elbow_nms_rad: float


@dataclass(frozen=True, eq=False)
class Replay:
    """One recorded swing: its clock from 0, measured states (n, 4), measured torque (n,),
    the initial state, and the support it hangs from."""

    time_s: np.ndarray
    x: np.ndarray
    torque_nm: np.ndarray
    x0: np.ndarray
    support: Support = Support.HOOK_1

    def window(self, duration_s: float | None) -> Replay:
        """The first ``duration_s`` of the swing (all of it for None)."""
        if duration_s is None:
            return self
        keep = self.time_s <= duration_s + 1e-9
        if keep.sum() < _FIT_SAMPLES:
            raise UsageError(f"--window {duration_s}", "shorter than the log's first samples")
        return replace(
            self, time_s=self.time_s[keep], x=self.x[keep], torque_nm=self.torque_nm[keep]
        )


def replay_of_swing(log: RunLog, swing: int = 0) -> Replay:
    """The ``swing``-th swing of ``log`` (the first by default) as a replay."""
    ticks = np.flatnonzero(log.swing == swing)
    if ticks.size < _FIT_SAMPLES:
        raise UsageError(
            str(log.path),
            f"the log has no swing {swing} of at least {_FIT_SAMPLES} samples",
            f"it has {log.n_swings} swing(s)",
        )
    t = log.time_s[ticks] - log.time_s[ticks[0]]
    x = log.x[ticks]
    torque = log.torque_nm[ticks]
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(torque))):
        raise UsageError(str(log.path), f"swing {swing} has NaN states or torques")
    x0 = x[0].copy()
    head = slice(0, _FIT_SAMPLES)
    for j in range(2):
        _curvature, c1, c0 = np.polyfit(t[head], x[head, j], 2)
        x0[j], x0[2 + j] = c0, c1
    return Replay(t, x, torque, x0)


def simulate(
    replay: Replay,
    damping: Damping,
    scene: SceneConfig | None = None,
    control_rate_hz: float = 300.0,
) -> np.ndarray:
    """The simulated states at the replay's sample times, (n, 4), replaying its torques."""
    base = scene if scene is not None else SceneConfig()
    contact = replace(base.contact, hook_bar_damping_nms_rad=damping.hook_bar_nms_rad)
    backend = SimBackend(
        SimConfig(scene=replace(base, contact=contact), control_rate_hz=control_rate_hz)
    )
    apply_elbow_damping(backend, damping.elbow_nms_rad)
    support = replay.support
    backend.reset(InitialCondition(fixed_point=None, x=tuple(replay.x0), support=support))
    period_s = backend.control_period_s
    n = math.ceil(replay.time_s[-1] / period_s - 1e-9)
    times = np.arange(n + 1) * period_s
    held = np.searchsorted(replay.time_s, times, side="right") - 1
    states = np.empty((n + 1, 4))
    states[0] = backend.pinned_state(support)
    for k in range(n):
        backend.apply(float(replay.torque_nm[held[k]]))
        backend.step()
        states[k + 1] = backend.pinned_state(support)
    backend.close()
    return np.column_stack([np.interp(replay.time_s, times, states[:, i]) for i in range(4)])


def apply_elbow_damping(backend: SimBackend, elbow_nms_rad: float) -> None:
    """Set the elbow joint's viscous damping in the backend's compiled model (the URDF's
    value otherwise; SceneConfig has no field for it)."""
    backend.model.dof_damping[backend.scene.dof_adr[ELBOW_JOINT]] = elbow_nms_rad


def trajectory_error(replay: Replay, simulated: np.ndarray) -> tuple[float, float]:
    """RMS position (rad) and velocity (rad/s) error over both joints."""
    error = simulated - replay.x
    return (
        float(np.sqrt(np.mean(error[:, :2] ** 2))),
        float(np.sqrt(np.mean(error[:, 2:] ** 2))),
    )


def cost(replay: Replay, damping: Damping, scene: SceneConfig | None = None) -> float:
    pos, vel = trajectory_error(replay, simulate(replay, damping, scene))
    return pos + VEL_WEIGHT_S * vel


@dataclass(frozen=True)
class SysidResult:
    """Start and fitted damping, their RMS errors (pos rad, vel rad/s), and the effort."""

    before: Damping
    after: Damping
    rms_before: tuple[float, float]
    rms_after: tuple[float, float]
    evaluations: int
    wall_s: float
    window_s: float

    def as_dict(self) -> dict:
        return {
            "before": vars(self.before),
            "after": vars(self.after),
            "rms_pos_rad": {"before": self.rms_before[0], "after": self.rms_after[0]},
            "rms_vel_rad_s": {"before": self.rms_before[1], "after": self.rms_after[1]},
            "evaluations": self.evaluations,
            "wall_s": self.wall_s,
            "window_s": self.window_s,
        }


@dataclass(frozen=True)
class FitOptions:
    """SHGO's search: damping bounds (N m s/rad), sampling points and iterations."""

    bounds_nms_rad: tuple[tuple[float, float], tuple[float, float]] = ((0.0, 0.15), (0.0, 0.15))
    n_points: int = 32
    iterations: int = 2
    local_maxiter: int = 20


def identify(
    replay: Replay,
    start: Damping,
    options: FitOptions | None = None,
    scene: SceneConfig | None = None,
) -> SysidResult:
    """Fit both dampings with SHGO (Sobol sampling, SLSQP local steps) from the cost of
    each replay; report the errors at ``start`` and at the fit."""
    options = options if options is not None else FitOptions()
    began = time.perf_counter()
    count = 0

    def objective(p: np.ndarray) -> float:
        nonlocal count
        count += 1
        return cost(replay, Damping(float(p[0]), float(p[1])), scene)

    fit = shgo(
        objective,
        bounds=list(options.bounds_nms_rad),
        n=options.n_points,
        iters=options.iterations,
        sampling_method="sobol",
        minimizer_kwargs={"options": {"maxiter": options.local_maxiter}},
    )
    after = Damping(float(fit.x[0]), float(fit.x[1]))
    if cost(replay, start, scene) < cost(replay, after, scene):
        after = start  # the search found nothing better than where it started
    return SysidResult(
        before=start,
        after=after,
        rms_before=trajectory_error(replay, simulate(replay, start, scene)),
        rms_after=trajectory_error(replay, simulate(replay, after, scene)),
        evaluations=count,
        wall_s=time.perf_counter() - began,
        window_s=float(replay.time_s[-1]),
    )


def scene_damping(scene: SceneConfig | None = None) -> Damping:
    """The damping a scene simulates with now (the URDF's unless the config overrides)."""
    backend = SimBackend(SimConfig(scene=scene if scene is not None else SceneConfig()))
    return Damping(
        backend.scene.hook_bar_damping_nms_rad,
        float(backend.model.dof_damping[backend.scene.dof_adr[ELBOW_JOINT]]),
    )


def write_parameters(path: str | Path, result: SysidResult, source: str) -> None:
    """Store the fitted damping as scene parameters (YAML), atomically."""
    path = Path(path)
    document = {
        "contact": {"hook_bar_damping_nms_rad": result.after.hook_bar_nms_rad},
        "elbow_damping_nms_rad": result.after.elbow_nms_rad,
        "identified_from": {"log": source, **result.as_dict()},
    }
    with atomic_write(path) as handle:
        handle.write("# Scene parameters identified by 'acromonk sysid'\n")
        yaml.safe_dump(document, handle, sort_keys=False)


def read_parameters(path: str | Path) -> Damping:
    """The damping stored by ``write_parameters``."""
    path = Path(path)
    try:
        document = yaml.safe_load(path.read_text(encoding="utf-8"))
        damping = Damping(
            float(document["contact"]["hook_bar_damping_nms_rad"]),
            float(document["elbow_damping_nms_rad"]),
        )
    except OSError as exc:
        raise UsageError(str(path), f"cannot read ({exc.strerror})") from None
    except (yaml.YAMLError, KeyError, TypeError, ValueError) as exc:
        raise UsageError(
            str(path),
            f"not a scene-parameter file ({exc.__class__.__name__}: {exc})",
            "write one with 'acromonk sysid LOG --write PATH'",
        ) from None
    if not all(math.isfinite(v) and v >= 0.0 for v in vars(damping).values()):
        raise UsageError(str(path), "damping values must be finite and >= 0")
    return damping
