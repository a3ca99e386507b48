"""Hermite–Simpson direct collocation of one swing (paper eq. 2), solved by IPOPT.

As Drake's DirectCollocation: N knots with states and inputs, equal free time steps h,
cubic Hermite state (knot slopes f(x_k, u_k)), first-order-hold input, the dynamics
enforced at each segment's midpoint, the running cost by the trapezoid rule over the
knots. Limits and bar clearance hold at knots and midpoints.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass

import casadi as cs
import numpy as np

from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.config import TrajoptConfig
from acromonk_bt.planning.dynamics import SymbolicDynamics, symbolic_dynamics
from acromonk_bt.trajectory import Trajectory

log = logging.getLogger(__name__)

_IPOPT_OPTIONS = {
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "ipopt.tol": 1e-8,
    "ipopt.constr_viol_tol": 1e-9,
    "ipopt.max_iter": 500,
    "print_time": False,
}


# Fractions of each segment where limits and clearance are imposed besides the knots: the
# cubic state can bulge between knots, and the plan must hold them at every 1 kHz sample.
# Between check points h/16 apart a cubic overshoots by ~3e-4 of a limit at most (measured),
# so the limits there are backed off by _BACKOFF of their value (and the clearance by 0.1 mm).
_CHECK_POINTS = tuple(k / 16 for k in range(1, 16))
_BACKOFF = 1e-3
_CLEARANCE_BACKOFF_M = 1e-4


def _hermite(s: float, xa: cs.SX, fa: cs.SX, xb: cs.SX, fb: cs.SX, h: cs.SX) -> cs.SX:
    """The cubic Hermite state at fraction ``s`` of the segments (columns) [xa, xb]."""
    s2, s3 = s * s, s * s * s
    return (
        (2 * s3 - 3 * s2 + 1) * xa
        + (s3 - 2 * s2 + s) * h * fa
        + (-2 * s3 + 3 * s2) * xb
        + (s3 - s2) * h * fb
    )


@dataclass(frozen=True)
class InitialGuess:
    """Decision values to start from: time step h (s), knot states (N, 4), inputs (N,)."""

    time_step_s: float
    x: np.ndarray
    u_nm: np.ndarray


@dataclass(frozen=True, eq=False)
class CollocationSolution:
    """A solved (or failed) swing: knots, IPOPT's verdict and the cost as Drake counts it."""

    config: TrajoptConfig
    support: Support
    time_s: np.ndarray  # (N,) knot times
    x: np.ndarray  # (N, 4) knot states
    u_nm: np.ndarray  # (N,) knot inputs
    xdot: np.ndarray  # (N, 4) f(x_k, u_k): the spline's knot slopes
    status: str  # IPOPT's return status, e.g. Solve_Succeeded
    success: bool
    iterations: int
    solve_time_s: float  # wall time of the IPOPT call
    cost: float  # W T + trapezoid of x'Qx + R u^2 over the knots
    max_defect: float  # max |xdot_c - f(x_c, u_c)| at the midpoints, Drake's form

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1])

    def trajectory(self) -> Trajectory:
        """The collocation splines: cubic Hermite state, first-order-hold input."""
        return Trajectory(self.time_s, self.x, self.u_nm, self.xdot)


def drake_cost(config: TrajoptConfig, time_s: np.ndarray, x: np.ndarray, u_nm: np.ndarray) -> float:
    """W T + sum over segments of h/2 (g_k + g_k+1), g = x'Qx + R u^2 (as Drake evaluates it)."""
    g = x**2 @ np.asarray(config.state_weight_diag) + config.torque_weight * u_nm**2
    h = np.diff(time_s)
    return float(config.time_weight * time_s[-1] + np.sum(h * (g[:-1] + g[1:]) / 2.0))


def bar_positions_yz(config: TrajoptConfig) -> np.ndarray:
    """Centres of the bar behind and the bar ahead of the support bar (at the origin), (2, 2)."""
    spacing = config.ladder_spacing_m
    ladder = Ladder((-spacing, 0.0, spacing), where="ladder_spacing_m")
    return np.array([ladder.bar_yz(0), ladder.bar_yz(2)])


def straight_line_guess(config: TrajoptConfig) -> InitialGuess:
    """The authors' guess: states on the straight line x0 -> xf over the guessed T, u = 0."""
    n = config.n_knots
    s = np.linspace(0.0, 1.0, n)[:, None]
    x = (1.0 - s) * np.asarray(config.x0) + s * np.asarray(config.xf)
    h = np.clip(
        config.initial_guess_duration_s / (n - 1), config.min_time_step_s, config.max_time_step_s
    )
    return InitialGuess(float(h), x, np.zeros(n))


class SwingProblem:
    """The collocation NLP of one behaviour for one support arm, built once, solved on demand."""

    def __init__(
        self,
        config: TrajoptConfig,
        support: Support = Support.HOOK_1,
        robot: RobotModel | None = None,
        dynamics: SymbolicDynamics | None = None,
    ) -> None:
        self.config = config
        self.support = Support(support)
        robot = robot if robot is not None else RobotModel(damping=config.damping)
        self.dynamics = dynamics if dynamics is not None else symbolic_dynamics(robot, support)
        self.bars_yz = bar_positions_yz(config)
        robot_reach = robot.reach_m
        Ladder((-config.ladder_spacing_m, 0.0, config.ladder_spacing_m)).check_span(robot_reach)
        self._build()

    def _build(self) -> None:
        c, n = self.config, self.config.n_knots
        f, hook = self.dynamics.f, self.dynamics.swing_hook_yz
        h = cs.SX.sym("h")
        X = cs.SX.sym("X", 4, n)
        U = cs.SX.sym("U", 1, n)
        F = f.map(n)(X, U)
        xa, xb, fa, fb = X[:, :-1], X[:, 1:], F[:, :-1], F[:, 1:]
        xc = (xa + xb) / 2 + h / 8 * (fa - fb)
        uc = (U[:, :-1] + U[:, 1:]) / 2
        fc = f.map(n - 1)(xc, uc)
        defect = xb - xa - h / 6 * (fa + 4 * fc + fb)  # = 2h/3 (xdot_c - f_c), Drake's defect
        inner = cs.horzcat(*(_hermite(s, xa, fa, xb, fb, h) for s in _CHECK_POINTS))
        p = hook.map(n + len(_CHECK_POINTS) * (n - 1))(cs.horzcat(X[:2, :], inner[:2, :]))
        clear = [cs.sum1((p - cs.DM(bar).reshape((2, 1))) ** 2) for bar in self.bars_yz]
        g_cost = cs.mtimes(cs.DM(c.state_weight_diag).T, X**2) + c.torque_weight * U**2
        cost = c.time_weight * (n - 1) * h + cs.sum2(h / 2 * (g_cost[:, :-1] + g_cost[:, 1:]))
        w = cs.vertcat(h, cs.vec(X), cs.vec(U))
        g = cs.vertcat(cs.vec(defect), cs.vec(inner), *(cs.vec(d) for d in clear))
        self._n_defect = 4 * (n - 1)
        self._solver = cs.nlpsol("swing", "ipopt", {"x": w, "f": cost, "g": g}, _IPOPT_OPTIONS)
        x_lim = np.asarray(c.state_limit)
        inner_lim = x_lim * (1.0 - _BACKOFF)
        r2 = (c.bar_clearance_m + _CLEARANCE_BACKOFF_M) ** 2
        n_inner = len(_CHECK_POINTS) * (n - 1)
        n_clear = 2 * (n + n_inner)
        zeros = np.zeros(self._n_defect)
        self._lbg = np.concatenate([zeros, np.tile(-inner_lim, n_inner), np.full(n_clear, r2)])
        self._ubg = np.concatenate([zeros, np.tile(inner_lim, n_inner), np.full(n_clear, np.inf)])
        lbX, ubX = np.tile(-x_lim, (n, 1)), np.tile(x_lim, (n, 1))
        lbX[0] = ubX[0] = c.x0
        lbX[-1] = ubX[-1] = c.xf
        lbU, ubU = np.full(n, -c.torque_limit_nm), np.full(n, c.torque_limit_nm)
        if c.zero_initial_torque:
            lbU[0] = ubU[0] = 0.0
        self._lbw = np.concatenate([[c.min_time_step_s], lbX.ravel(), lbU])
        self._ubw = np.concatenate([[c.max_time_step_s], ubX.ravel(), ubU])

    def solve(self, guess: InitialGuess | None = None) -> CollocationSolution:
        """Run IPOPT from ``guess`` (default: the straight line) and collect the result."""
        c, n = self.config, self.config.n_knots
        guess = guess if guess is not None else straight_line_guess(c)
        w0 = np.concatenate([[guess.time_step_s], np.asarray(guess.x).ravel(), guess.u_nm])
        start = time.perf_counter()
        out = self._solver(x0=w0, lbx=self._lbw, ubx=self._ubw, lbg=self._lbg, ubg=self._ubg)
        elapsed = time.perf_counter() - start
        stats = self._solver.stats()
        w = np.asarray(out["x"]).ravel()
        h = float(w[0])
        x = w[1 : 1 + 4 * n].reshape(n, 4)
        u = w[1 + 4 * n :]
        time_s = h * np.arange(n)
        xdot = np.asarray(self.dynamics.f.map(n)(x.T, u[None, :])).T
        integrated = np.asarray(out["g"]).ravel()[: self._n_defect].reshape(n - 1, 4)
        max_defect = float(np.max(np.abs(integrated)) * 3.0 / (2.0 * h))
        log.info(
            "%s %s: %s after %d iterations",
            c.behavior,
            self.support.value,
            stats["return_status"],
            stats["iter_count"],
        )
        return CollocationSolution(
            config=c,
            support=self.support,
            time_s=time_s,
            x=x,
            u_nm=u,
            xdot=xdot,
            status=str(stats["return_status"]),
            success=bool(stats["success"]),
            iterations=int(stats["iter_count"]),
            solve_time_s=elapsed,
            cost=drake_cost(c, time_s, x, u),
            max_defect=max_defect,
        )
