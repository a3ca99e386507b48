"""System identification from the robot's logs: the elbow's armature, viscous and Coulomb
friction and torque scale and the hook-on-bar damping (and, on request, corrections to the
URDF's inertial parameters), fitted jointly over whole swings of several logs.

Each replay starts at the logged state at the release switch (the last release sample
before the swing; the first sample of a swing from rest) and applies the logged measured
elbow torque, each sample's value over the interval before it (``interval_torques``). It
runs in the pinned Pinocchio model hanging from hook_1 (no contact: the support hook stays
seated through a swing, and the swing hook is 20 mm off the bar behind at the switch and 40
mm off 40 ms later), written as the planar two-link closed form whose coefficients are read
from that model, so that one pass integrates a whole population of candidate parameters at
once (RK4, ~1 ms steps). The fit is SciPy's differential evolution over that population;
logs the fit did not use validate it. ``simulate_in_scene`` replays the same torques in the
MuJoCo contact scene as a check.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from scipy.optimize import differential_evolution

from acromonk_bt.backend import InitialCondition
from acromonk_bt.errors import UsageError
from acromonk_bt.eval.logs import RunLog, read_log
from acromonk_bt.identified import JointParameters
from acromonk_bt.model import PinnedModel, RobotModel, Support
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig

VEL_WEIGHT_S = 0.1  # cost = RMS pos error (rad) + 0.1 s * RMS vel error (rad/s)
COULOMB_SMOOTHING_RAD_S = 0.05  # sign(dq2) as tanh(dq2 / 0.05): smooth for RK4
MAX_STEP_S = 0.0012  # RK4 sub-steps of at most ~1 ms between the log's ~3.3 ms samples
_MIN_SAMPLES = 10
# The fitted vector, in this order (JointParameters field names).
FITTED = (
    "elbow_armature_kg_m2",
    "elbow_viscous_nms_rad",
    "elbow_coulomb_nm",
    "hook_bar_viscous_nms_rad",
    "elbow_torque_scale",
)
# Optional corrections to the URDF's inertial parameters (``identify(inertial=True)``), as
# base parameters of the planar model: link 2's first moment m2 c2 scaled and turned about
# the elbow (it sets both the coupling h(q2) and link 2's gravity), and the support arm's
# gravity moment (m1 c1 + m2 l1) scaled and turned about the hook. Not read by the scene,
# the planner or the controllers yet: fitted and reported only.
INERTIAL = (
    "link2_moment_scale",
    "link2_moment_turn_rad",
    "link1_moment_scale",
    "link1_moment_turn_rad",
)
NO_INERTIAL_CORRECTION = {
    "link2_moment_scale": 1.0,
    "link2_moment_turn_rad": 0.0,
    "link1_moment_scale": 1.0,
    "link1_moment_turn_rad": 0.0,
}
DEFAULT_BOUNDS = {
    "elbow_armature_kg_m2": (0.0, 0.02),  # qdd100 rotor x 6^2 is ~0.005: room on both sides
    "elbow_viscous_nms_rad": (0.0, 0.3),
    "elbow_coulomb_nm": (0.0, 0.3),
    "hook_bar_viscous_nms_rad": (0.0, 0.15),
    "elbow_torque_scale": (0.7, 1.4),
    "link2_moment_scale": (0.7, 1.3),
    "link2_moment_turn_rad": (-0.2, 0.2),
    "link1_moment_scale": (0.8, 1.2),
    "link1_moment_turn_rad": (-0.1, 0.1),
}


@dataclass(frozen=True, eq=False)
class Replay:
    """One recorded swing from its release switch: clock from 0, logged states (n, 4), the
    torque (n,) that acted from each sample to the next (``interval_torques``), and its
    support."""

    name: str
    time_s: np.ndarray
    x: np.ndarray
    torque_nm: np.ndarray
    support: Support = Support.HOOK_1

    @property
    def x0(self) -> np.ndarray:
        """The logged state at the release switch, where the replay starts."""
        return self.x[0]

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1])


def interval_torques(measured_nm: np.ndarray) -> np.ndarray:
    """The torque over each interval [t_k, t_k+1] from the torques measured at the samples:
    the one measured at t_k+1 (the last is repeated).

    The motor's reply to the command of tick k carries the torque it produced since the
    command of tick k-1: on BF_tvlqr_1x (where the command is the whole torque) the measured
    torque is 0.97 x the previous tick's command (RMS 0.10 N m against 0.20 for the same
    tick's). At the release switch this matters most: the first swing sample comes 6-14 ms
    after the last BR sample and measures 0 N m, where holding the BR sample forward pushed the
    kick's 2.3-2.8 N m across that gap (BF_tvlqr_1x's replay 0.206 -> 0.129 rad RMS with the
    same joints, docs/fidelity.md).
    """
    measured_nm = np.asarray(measured_nm, dtype=float)
    return np.concatenate([measured_nm[1:], measured_nm[-1:]])


def swing_span(log: RunLog, swing: int) -> np.ndarray:
    """The tick indices of the ``swing``-th swing of ``log``, from its release switch.

    The swing's ticks are the log's (``state_machine_flag`` 1, or where it has a plan);
    leading ticks whose plan is all exactly 0 are the release still running (the older
    FB_pd_1x_ log carries des 0.0 through its FR kick). The span starts at the tick
    before the plan starts when that tick is a release tick, at the first tick otherwise.
    """
    ticks = np.flatnonzero(log.swing == swing)
    plan_zero = np.all(log.x_des[ticks] == 0.0, axis=1)
    ticks = ticks[np.argmax(~plan_zero) :] if not plan_zero.all() else ticks[:0]
    if ticks.size < _MIN_SAMPLES:
        raise UsageError(
            str(log.path),
            f"the log has no swing {swing} of at least {_MIN_SAMPLES} samples",
            f"it has {log.n_swings} swing(s)",
        )
    before = ticks[0] - 1
    start = before if before >= 0 and log.swing[before] in (-1, swing) else ticks[0]
    return np.arange(start, ticks[-1] + 1)


def replay_of_swing(log: RunLog, swing: int = 0, name: str | None = None) -> Replay:
    """The ``swing``-th swing of ``log`` (the first by default), from its release switch
    (``swing_span``)."""
    span = swing_span(log, swing)
    start = span[0]
    x, torque = log.x[span], interval_torques(log.torque_nm[span])
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(torque))):
        raise UsageError(str(log.path), f"swing {swing} has NaN states or torques")
    t = log.time_s[span] - log.time_s[start]
    return Replay(name or log.path.stem, t, x, torque)


def replays_of(paths: list[Path]) -> list[Replay]:
    """The first swing of each log."""
    return [replay_of_swing(read_log(p)) for p in paths]


@dataclass(frozen=True)
class PlanarDynamics:
    """The pinned model's M(q), Coriolis and g(q) in the planar two-link closed form

    ``M = [[m0 + 2h, m1 + h], [m1 + h, m1]]``, ``h = a cos q2 + b sin q2``,
    ``g = [s1 sin q1 + c1 cos q1 + s12 sin q12 + c12 cos q12, s12 sin q12 + c12 cos q12]``,
    coefficients read from a ``PinnedModel`` by least squares (exact to rounding).
    """

    m0: float
    m1: float
    a: float
    b: float
    s1: float
    c1: float
    s12: float
    c12: float

    @classmethod
    def of(cls, pinned: PinnedModel) -> PlanarDynamics:
        q = np.random.default_rng(0).uniform(-math.pi, math.pi, (24, 2))
        trig = np.column_stack([np.ones(len(q)), np.cos(q[:, 1]), np.sin(q[:, 1])])
        masses = np.array([pinned.mass_matrix(qi) for qi in q])
        (m11_0, two_a, two_b), *_ = np.linalg.lstsq(trig, masses[:, 0, 0], rcond=None)
        q12 = q[:, 0] + q[:, 1]
        basis = np.column_stack([np.sin(q[:, 0]), np.cos(q[:, 0]), np.sin(q12), np.cos(q12)])
        gravity = np.array([pinned.gravity(qi) for qi in q])
        (s1, c1, s12, c12), *_ = np.linalg.lstsq(basis, gravity[:, 0], rcond=None)
        dynamics = cls(float(m11_0), float(masses[0, 1, 1]), two_a / 2, two_b / 2, s1, c1, s12, c12)
        worst = max(
            float(np.max(np.abs(dynamics.mass_matrix(qi) - m)))
            for qi, m in zip(q, masses, strict=True)
        )
        worst = max(worst, float(np.max(np.abs(dynamics.gravity(q.T) - gravity.T))))
        if worst > 1e-9:
            raise UsageError("sysid", f"the model is not a planar two-link (off by {worst:.1e})")
        return dynamics

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        h = self.a * math.cos(q[1]) + self.b * math.sin(q[1])
        return np.array([[self.m0 + 2 * h, self.m1 + h], [self.m1 + h, self.m1]])

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """g(q) for q of shape (2, ...)."""
        q12 = q[0] + q[1]
        g2 = self.s12 * np.sin(q12) + self.c12 * np.cos(q12)
        return np.array([self.s1 * np.sin(q[0]) + self.c1 * np.cos(q[0]) + g2, g2])

    def acceleration(self, x: np.ndarray, u: float, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """ddq1, ddq2 for states ``x`` (4, S) under torque ``u`` and parameters ``p``
        (5, S) in ``FITTED`` order, or (9, S) followed by the ``INERTIAL`` corrections.

        Turning link 2's first moment by d about the elbow is evaluating h and link 2's
        gravity at q2 + d (its inertia about the elbow does not change).
        """
        q1, q2, dq1, dq2 = x
        armature, viscous, coulomb, hook_bar, torque_scale = p[:5]
        k2, d2, k1, d1 = p[5:] if len(p) > 5 else (1.0, 0.0, 1.0, 0.0)
        cos2, sin2 = np.cos(q2 + d2), np.sin(q2 + d2)
        h = k2 * (self.a * cos2 + self.b * sin2)
        dh = k2 * (-self.a * sin2 + self.b * cos2)
        q12 = q1 + q2 + d2
        g2 = k2 * (self.s12 * np.sin(q12) + self.c12 * np.cos(q12))
        g1 = k1 * (self.s1 * np.sin(q1 + d1) + self.c1 * np.cos(q1 + d1)) + g2
        rhs1 = -dh * (2.0 * dq1 * dq2 + dq2 * dq2) - g1 - hook_bar * dq1
        friction = viscous * dq2 + coulomb * np.tanh(dq2 / COULOMB_SMOOTHING_RAD_S)
        rhs2 = torque_scale * u + dh * dq1 * dq1 - g2 - friction
        m11, m12, m22 = self.m0 + 2.0 * h, self.m1 + h, self.m1 + armature
        det = m11 * m22 - m12 * m12
        return (m22 * rhs1 - m12 * rhs2) / det, (m11 * rhs2 - m12 * rhs1) / det


def parameter_matrix(
    candidates: list[JointParameters], inertial: dict[str, float] | None = None
) -> np.ndarray:
    """(5, S): the candidates' ``FITTED`` values, one column each; (9, S) with the
    ``INERTIAL`` corrections ``inertial`` (the same for every candidate) below them."""
    rows = [[getattr(c, name) for c in candidates] for name in FITTED]
    if inertial is not None:
        rows += [[inertial[name]] * len(candidates) for name in INERTIAL]
    return np.array(rows, dtype=float)


def joints_of(vector: np.ndarray) -> JointParameters:
    return JointParameters(**{name: float(v) for name, v in zip(FITTED, vector, strict=True)})


def simulate(replay: Replay, p: np.ndarray, dynamics: PlanarDynamics) -> np.ndarray:
    """Replayed states at the replay's sample times for each candidate, (S, n, 4).

    ``p`` is (5, S) or (9, S) (see ``parameter_matrix``). RK4, ``replay.torque_nm[k]`` from sample k
    to k+1.
    """
    n_candidates = p.shape[1]
    x = np.repeat(replay.x0[:, None], n_candidates, axis=1).astype(float)
    out = np.empty((n_candidates, replay.time_s.size, 4))
    out[:, 0] = x.T

    def f(state: np.ndarray, u: float) -> np.ndarray:
        ddq1, ddq2 = dynamics.acceleration(state, u, p)
        return np.stack([state[2], state[3], ddq1, ddq2])

    for k, dt in enumerate(np.diff(replay.time_s)):
        u = float(replay.torque_nm[k])
        n_sub = max(1, math.ceil(dt / MAX_STEP_S))
        h = dt / n_sub
        for _ in range(n_sub):
            k1 = f(x, u)
            k2 = f(x + 0.5 * h * k1, u)
            k3 = f(x + 0.5 * h * k2, u)
            k4 = f(x + h * k3, u)
            x = x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        out[:, k + 1] = x.T
    return out


def trajectory_error(replay: Replay, simulated: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """RMS position (rad) and velocity (rad/s) error over both joints, per candidate."""
    error = simulated - replay.x[None]
    bad = ~np.all(np.isfinite(error), axis=(1, 2))
    error[bad] = 10.0  # a diverged candidate is simply bad
    pos = np.sqrt(np.mean(error[..., :2] ** 2, axis=(1, 2)))
    vel = np.sqrt(np.mean(error[..., 2:] ** 2, axis=(1, 2)))
    return pos, vel


@dataclass(frozen=True)
class LogError:
    """One log's replay error: RMS position (rad) and velocity (rad/s)."""

    name: str
    rms_pos_rad: float
    rms_vel_rad_s: float


def errors(
    replays: list[Replay],
    joints: JointParameters,
    dynamics: PlanarDynamics,
    inertial: dict[str, float] | None = None,
) -> list[LogError]:
    p = parameter_matrix([joints], inertial)
    result = []
    for r in replays:
        pos, vel = trajectory_error(r, simulate(r, p, dynamics))
        result.append(LogError(r.name, float(pos[0]), float(vel[0])))
    return result


WINDOW_S = 1.0  # ``window_errors``: replays of this length ...
WINDOW_STEP_S = 0.25  # ... restarted from the logged state this often


@dataclass(frozen=True)
class WindowError:
    """The replay restarted from the logged state at ``start_s`` for ``WINDOW_S``: RMS
    position error over both joints, rad."""

    start_s: float
    rms_pos_rad: float


def window_errors(
    replay: Replay,
    joints: JointParameters,
    dynamics: PlanarDynamics,
    inertial: dict[str, float] | None = None,
    window_s: float = WINDOW_S,
    step_s: float = WINDOW_STEP_S,
) -> list[WindowError]:
    """Where a replay departs: short replays from the logged state every ``step_s``.

    A whole-swing RMS mixes an error made early with everything it causes later; a window
    restarted from the log charges each phase only with its own (docs/fidelity.md, ZF_pd_1x).
    """
    p = parameter_matrix([joints], inertial)
    out = []
    for start_s in np.arange(0.0, max(replay.duration_s - window_s, 0.0) + 1e-9, step_s):
        keep = (replay.time_s >= start_s - 1e-9) & (replay.time_s <= start_s + window_s)
        if keep.sum() < _MIN_SAMPLES:
            continue
        window = Replay(
            replay.name,
            replay.time_s[keep] - replay.time_s[keep][0],
            replay.x[keep],
            replay.torque_nm[keep],
            replay.support,
        )
        pos, _ = trajectory_error(window, simulate(window, p, dynamics))
        out.append(WindowError(float(start_s), float(pos[0])))
    return out


@dataclass(frozen=True)
class FitOptions:
    """Differential evolution's search: bounds per fitted parameter, population size
    (times the number of parameters), generations, seed."""

    bounds: dict[str, tuple[float, float]] = field(default_factory=lambda: dict(DEFAULT_BOUNDS))
    population: int = 10
    generations: int = 40
    seed: int = 0


@dataclass(frozen=True)
class SysidResult:
    """The fit: start and fitted parameters, per-log errors at each (fitted and held-out
    logs), and the effort."""

    before: JointParameters
    after: JointParameters
    fitted: tuple[str, ...]
    held_out: tuple[str, ...]
    errors_before: tuple[LogError, ...]
    errors_after: tuple[LogError, ...]
    evaluations: int
    wall_s: float
    # the fitted INERTIAL corrections (identify(inertial=True)), None when not fitted
    inertial_after: dict[str, float] | None = None

    def as_dict(self) -> dict:
        def table(rows: tuple[LogError, ...]) -> dict:
            return {
                e.name: {"rms_pos_rad": e.rms_pos_rad, "rms_vel_rad_s": e.rms_vel_rad_s}
                for e in rows
            }

        return {
            "before": self.before.as_dict(),
            "after": self.after.as_dict(),
            "fitted_logs": list(self.fitted),
            "held_out_logs": list(self.held_out),
            "errors_before": table(self.errors_before),
            "errors_after": table(self.errors_after),
            "evaluations": self.evaluations,
            "wall_s": self.wall_s,
            "inertial_after": self.inertial_after,
        }


def identify(
    fit_on: list[Replay],
    held_out: list[Replay],
    start: JointParameters,
    options: FitOptions | None = None,
    model: RobotModel | None = None,
    inertial: bool = False,
) -> SysidResult:
    """Fit ``FITTED`` (and the ``INERTIAL`` corrections when ``inertial``) jointly over
    ``fit_on`` (mean cost per log) with differential evolution, the whole population
    integrated in one pass per log; report every log's error at ``start`` and at the fit."""
    if not fit_on:
        raise UsageError("sysid", "no log to fit on")
    options = options if options is not None else FitOptions()
    dynamics = PlanarDynamics.of((model or RobotModel()).pinned(Support.HOOK_1))
    names = FITTED + (INERTIAL if inertial else ())
    began = time.perf_counter()
    count = 0

    def objective(p: np.ndarray) -> np.ndarray:
        nonlocal count
        p = p if p.ndim == 2 else p[:, None]
        count += p.shape[1]
        total = np.zeros(p.shape[1])
        for r in fit_on:
            pos, vel = trajectory_error(r, simulate(r, p, dynamics))
            total += pos + VEL_WEIGHT_S * vel
        return total / len(fit_on)

    x0 = parameter_matrix([start], NO_INERTIAL_CORRECTION if inertial else None)[:, 0]
    lower, upper = ([options.bounds[n][i] for n in names] for i in (0, 1))
    fit = differential_evolution(
        objective,
        bounds=[options.bounds[name] for name in names],
        popsize=options.population,
        maxiter=options.generations,
        seed=options.seed,
        vectorized=True,
        updating="deferred",
        polish=False,
        tol=1e-6,
        x0=x0.clip(lower, upper),
    )
    after = joints_of(fit.x[: len(FITTED)])
    inertial_after = (
        {n: float(v) for n, v in zip(INERTIAL, fit.x[len(FITTED) :], strict=True)}
        if inertial
        else None
    )
    everything = [*fit_on, *held_out]
    return SysidResult(
        before=start,
        after=after,
        fitted=tuple(r.name for r in fit_on),
        held_out=tuple(r.name for r in held_out),
        errors_before=tuple(errors(everything, start, dynamics)),
        errors_after=tuple(errors(everything, after, dynamics, inertial_after)),
        evaluations=count,
        wall_s=time.perf_counter() - began,
        inertial_after=inertial_after,
    )


def simulate_in_scene(
    replay: Replay, joints: JointParameters, scene: SceneConfig | None = None
) -> np.ndarray:
    """The replay in the MuJoCo contact scene (hook seated on its bar), (n, 4)."""
    base = scene if scene is not None else SceneConfig()
    backend = SimBackend(SimConfig(scene=replace(base, joints=joints)))
    support = replay.support
    backend.reset(InitialCondition(fixed_point=None, x=tuple(replay.x0), support=support))
    period_s = backend.control_period_s
    n = math.ceil(replay.duration_s / period_s - 1e-9)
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
