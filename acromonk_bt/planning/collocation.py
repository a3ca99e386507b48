"""Hermite–Simpson direct collocation of one swing (paper eq. 2), solved by IPOPT.

As Drake's DirectCollocation: N knots with states and inputs, equal free time steps h,
cubic Hermite state (knot slopes f(x_k, u_k)), first-order-hold input, the dynamics
enforced at each segment's midpoint, the running cost by the trapezoid rule over the
knots. The state limits hold on the whole spline (the Bezier hull of each cubic), the
input's at the knots (linear between them); the groove's bar clearance and the hook
shell's hold at the knots, at fixed fractions of each segment and at the poses the planner
adds where the 1 kHz samples dip (``shell_dips``, ``with_shell_points``).
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import casadi as cs
import numpy as np

from acromonk_bt.hook_shell import shell_rest_yz
from acromonk_bt.hooks import SHELL_RADIUS_M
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
    "ipopt.max_iter": 300,  # a start that needs more is a poor start: let the next one try
    "print_time": False,
}
# Starting from a solution: keep its multipliers and stay close to its active set.
_WARM_OPTIONS = {
    "ipopt.warm_start_init_point": "yes",
    "ipopt.mu_init": 1e-6,
    "ipopt.warm_start_bound_push": 1e-9,
    "ipopt.warm_start_mult_bound_push": 1e-9,
    "ipopt.warm_start_slack_bound_push": 1e-9,
}


# Fractions of each segment where the bar clearance is imposed besides the knots. The hook
# moves up to ~4 m/s, so between two checks it can cut a bar's circle on a chord; the
# planner then raises the clearance at the checks (``set_clearance_margin``) and re-solves.
_CLEARANCE_POINTS = tuple(k / 16 for k in range(1, 16))
# The hook shell (``hook_clearance_m``) is checked at fewer fractions (TrajoptConfig.
# hook_checks_per_segment, evenly spaced): ~40 points per pose make it the bulk of the
# constraints; the 1 kHz check (verify.check_plan) covers the rest.


def hook_outline_function(hook_yz: cs.Function, rest_yz: np.ndarray) -> cs.Function:
    """q -> (2, m) world points of the swing hook's shell (hook_yz: q -> groove (y, z))."""
    q = cs.SX.sym("q", 2)
    c, s = cs.cos(q[0] + q[1]), cs.sin(q[0] + q[1])
    rot = cs.vertcat(cs.horzcat(c, -s), cs.horzcat(s, c))
    points = cs.repmat(hook_yz(q), 1, rest_yz.shape[0]) + rot @ cs.DM(rest_yz.T)
    return cs.Function("swing_hook_outline", [q], [points], ["q"], ["yz"])


def _hermite(s: float, xa: cs.MX, fa: cs.MX, xb: cs.MX, fb: cs.MX, h: cs.MX) -> cs.MX:
    """The cubic Hermite state at fraction ``s`` of the segments (columns) [xa, xb]."""
    s2, s3 = s * s, s * s * s
    return (
        (2 * s3 - 3 * s2 + 1) * xa
        + (s3 - 2 * s2 + s) * h * fa
        + (-2 * s3 + 3 * s2) * xb
        + (s3 - s2) * h * fb
    )


def _hull_points(xa: cs.MX, fa: cs.MX, xb: cs.MX, fb: cs.MX, h: cs.MX) -> cs.MX:
    """Inner Bezier control points of each cubic segment, split once at its middle.

    A cubic lies in the convex hull of its control points, so bounding these five (and the
    knots) bounds the state at every instant of the segment, not only at samples.
    """
    p0, p1, p2, p3 = xa, xa + h * fa / 3, xb - h * fb / 3, xb
    return cs.horzcat(
        (p0 + p1) / 2,
        (p0 + 2 * p1 + p2) / 4,
        (p0 + 3 * p1 + 3 * p2 + p3) / 8,
        (p1 + 2 * p2 + p3) / 4,
        (p2 + p3) / 2,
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
    cost: float  # W T + trapezoid of x'Qx + R u^2 + E u dq2 over the knots
    max_defect: float  # max |xdot_c - f(x_c, u_c)| at the midpoints, Drake's form
    warm_start: tuple[np.ndarray, np.ndarray, np.ndarray] | None = field(default=None, repr=False)

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1])

    def trajectory(self) -> Trajectory:
        """The collocation splines: cubic Hermite state, first-order-hold input."""
        return Trajectory(self.time_s, self.x, self.u_nm, self.xdot)


def drake_cost(config: TrajoptConfig, time_s: np.ndarray, x: np.ndarray, u_nm: np.ndarray) -> float:
    """W T + sum over segments of h/2 (g_k + g_k+1), g = x'Qx + R u^2 + E u dq2 (as Drake
    evaluates the running cost; E = 0 in the authors' problem)."""
    g = (
        x**2 @ np.asarray(config.state_weight_diag)
        + config.torque_weight * u_nm**2
        + config.energy_weight * u_nm * x[:, 3]
    )
    h = np.diff(time_s)
    return float(config.time_weight * time_s[-1] + np.sum(h * (g[:-1] + g[1:]) / 2.0))


def bar_positions_yz(config: TrajoptConfig, reach_m: float | None = None) -> np.ndarray:
    """Centres of the bar behind and the bar ahead of the support bar (at the origin), (2, 2).

    With ``reach_m`` (the robot's), a spacing it cannot span is refused.
    """
    ahead = config.ladder_spacing_m
    behind = ahead if config.spacing_behind_m is None else config.spacing_behind_m
    ladder = Ladder((-behind, 0.0, ahead), where="ladder_spacing_m")
    if reach_m is not None:
        ladder.check_span(reach_m)
    return np.array([ladder.bar_yz(0), ladder.bar_yz(2)])


def straight_line_guess(config: TrajoptConfig, duration_s: float) -> InitialGuess:
    """The authors' guess: states on the straight line x0 -> xf over ``duration_s``, u = 0."""
    n = config.n_knots
    s = np.linspace(0.0, 1.0, n)[:, None]
    x = (1.0 - s) * np.asarray(config.x0) + s * np.asarray(config.xf)
    h = np.clip(duration_s / (n - 1), *config.time_step_bounds_s())
    return InitialGuess(float(h), x, np.zeros(n))


class SwingProblem:
    """The collocation NLP of one behaviour for one support arm, built once, solved on demand."""

    def __init__(
        self,
        config: TrajoptConfig,
        support: Support = Support.HOOK_1,
        robot: RobotModel | None = None,
        dynamics: SymbolicDynamics | None = None,
        shell_points: tuple[tuple[int, float], ...] = (),
    ) -> None:
        self.support = Support(support)
        self.config = config = config.for_support(self.support)
        robot = robot if robot is not None else RobotModel(damping=config.damping)
        self.robot = robot
        self.dynamics = dynamics if dynamics is not None else symbolic_dynamics(robot, support)
        # (segment, fraction) poses where the shell's clearance is also imposed: added by
        # the planner where the 1 kHz samples dip between the evenly spaced checks
        self.shell_points = tuple(shell_points)
        self.bars_yz = bar_positions_yz(config, robot.reach_m)
        self.bar_radius_m = Ladder((0.0, config.ladder_spacing_m)).radius_m
        self.outline_rest_yz = shell_rest_yz(robot, self.bar_radius_m)
        self._build()

    def _build(self) -> None:
        c, n = self.config, self.config.n_knots
        f, hook = self.dynamics.f, self.dynamics.swing_hook_yz
        # An MX graph of mapped SX functions: IPOPT's derivatives are then generated per
        # function, not per expression, which builds the solvers ~10x faster than an
        # all-SX graph (0.1 s vs 1.2 s) for ~1.5x slower evaluations.
        h = cs.MX.sym("h")
        X = cs.MX.sym("X", 4, n)
        U = cs.MX.sym("U", 1, n)
        F = f.map(n)(X, U)
        xa, xb, fa, fb = X[:, :-1], X[:, 1:], F[:, :-1], F[:, 1:]
        xc = (xa + xb) / 2 + h / 8 * (fa - fb)
        uc = (U[:, :-1] + U[:, 1:]) / 2
        fc = f.map(n - 1)(xc, uc)
        defect = xb - xa - h / 6 * (fa + 4 * fc + fb)  # = 2h/3 (xdot_c - f_c), Drake's defect
        hull = _hull_points(xa, fa, xb, fb, h)
        inner = cs.horzcat(*(_hermite(s, xa, fa, xb, fb, h)[:2, :] for s in _CLEARANCE_POINTS))
        points = hook.map(n + inner.shape[1])(cs.horzcat(X[:2, :], inner))
        bars = [cs.sum1((points - cs.DM(bar).reshape((2, 1))) ** 2) for bar in self.bars_yz]
        g_cost = cs.mtimes(cs.DM(c.state_weight_diag).T, X**2) + c.torque_weight * U**2
        if c.energy_weight:
            g_cost += c.energy_weight * U * X[3, :]  # the elbow's power, W
        cost = c.time_weight * (n - 1) * h + cs.sum2(h / 2 * (g_cost[:, :-1] + g_cost[:, 1:]))
        w = cs.vertcat(h, cs.vec(X), cs.vec(U))
        outline: list[cs.MX] = []
        if c.hook_clearance_m is not None:
            shell = hook_outline_function(hook, self.outline_rest_yz)
            m = c.hook_checks_per_segment
            fractions = [k / (m + 1) for k in range(1, m + 1)]
            poses = cs.horzcat(
                X[:2, :], *(_hermite(s, xa, fa, xb, fb, h)[:2, :] for s in fractions)
            )
            pts = shell.map(poses.shape[1])(poses)
            outline = [cs.sum1((pts - cs.DM(bar).reshape((2, 1))) ** 2).T for bar in self.bars_yz]
            # the added poses last, each with both bars, so that a problem with more of them
            # extends this one's constraint vector (polish pads the multipliers)
            for k, frac in self.shell_points:
                pose = _hermite(frac, X[:, k], F[:, k], X[:, k + 1], F[:, k + 1], h)[:2]
                pts = shell(pose)
                outline += [
                    cs.sum1((pts - cs.DM(bar).reshape((2, 1))) ** 2).T for bar in self.bars_yz
                ]
        g = cs.vertcat(
            cs.vec(defect),
            cs.vec(hull),
            *(cs.vec(d[:, :n]) for d in bars),  # clearance at the knots
            *(cs.vec(d[:, n:]) for d in bars),  # ... and between them
            *outline,  # the hook's shell off both bars
        )
        nlp = {"x": w, "f": cost, "g": g}
        self._cold = cs.nlpsol("swing", "ipopt", nlp, _IPOPT_OPTIONS)
        self._warm = cs.nlpsol("swing_warm", "ipopt", nlp, {**_IPOPT_OPTIONS, **_WARM_OPTIONS})

        x_lim = np.asarray(c.state_limit)
        n_defect, n_hull = defect.numel(), hull.numel()
        n_knot_clear, n_inner_clear = 2 * n, 2 * inner.shape[1]
        n_outline = sum(o.numel() for o in outline)
        self._n_defect = n_defect
        self._clearance = slice(n_defect + n_hull, n_defect + n_hull + n_knot_clear + n_inner_clear)
        radii = self._shell_radii_m() * (1 + len(self.shell_points)) if outline else []
        shell_lb = [np.full(o.numel(), r**2) for o, r in zip(outline, radii, strict=True)]
        self._n_g = int(g.numel())
        self._lbg = np.concatenate(
            [
                np.zeros(n_defect),
                np.tile(-x_lim, hull.shape[1]),
                np.zeros(n_knot_clear + n_inner_clear),
                *shell_lb,
            ]
        )
        self._ubg = np.concatenate(
            [
                np.zeros(n_defect),
                np.tile(x_lim, hull.shape[1]),
                np.full(n_knot_clear + n_inner_clear + n_outline, np.inf),
            ]
        )
        self.set_clearance_margin(0.0)
        # The relaxed problem: limits at the knots only, no clearance (converges in a
        # fraction of the iterations from a straight line, which may pass through a bar).
        self._relaxed_lbg = self._lbg.copy()
        self._relaxed_ubg = self._ubg.copy()
        self._relaxed_lbg[n_defect:] = -np.inf
        self._relaxed_ubg[n_defect:] = np.inf
        lbX, ubX = np.tile(-x_lim, (n, 1)), np.tile(x_lim, (n, 1))
        lbX[0] = ubX[0] = c.x0
        lbX[-1] = ubX[-1] = c.xf
        lbU, ubU = np.full(n, -c.torque_limit_nm), np.full(n, c.torque_limit_nm)
        if c.zero_initial_torque:
            lbU[0] = ubU[0] = 0.0
        h_lo, h_hi = c.time_step_bounds_s()
        self._lbw = np.concatenate([[h_lo], lbX.ravel(), lbU])
        self._ubw = np.concatenate([[h_hi], ubX.ravel(), ubU])

    def shell_clearance_m(self, q: np.ndarray) -> np.ndarray:
        """Gap (m) between the swing hook's shell and each bar's surface at ``q``, per bar."""
        shell = hook_outline_function(self.dynamics.swing_hook_yz, self.outline_rest_yz)
        points = np.asarray(shell(np.asarray(q, dtype=float)[:2])).T
        gaps = [np.min(np.linalg.norm(points - bar, axis=1)) for bar in self.bars_yz]
        return np.asarray(gaps) - self.bar_radius_m - SHELL_RADIUS_M

    def _shell_radii_m(self) -> list[float]:
        """Per bar, the least distance from a shell point (a capsule centre) to its centre.

        ``hook_clearance_m`` from the bar's surface, but never more than x0 and xf have:
        a swing starts at the bar it was released from (less ``release_shell_margin_m``)
        and ends at the mouth of the next.
        """
        c = self.config
        start = self.shell_clearance_m(c.x0) - c.release_shell_margin_m
        ends = np.minimum(start, self.shell_clearance_m(c.xf))
        gaps = np.minimum(c.hook_clearance_m or 0.0, np.maximum(ends, 0.0))
        return [self.bar_radius_m + SHELL_RADIUS_M + g for g in gaps]

    def required_shell_gap_m(self) -> np.ndarray:
        """Per bar, the gap the shell keeps from the bar's surface at the checks (m)."""
        return np.asarray(self._shell_radii_m()) - self.bar_radius_m - SHELL_RADIUS_M

    def shell_gaps_m(self, solution: CollocationSolution, rate_hz: float) -> tuple:
        """Sample times (s) and the shell's gap to each bar's surface there, (M, 2) m."""
        samples = solution.trajectory().resampled(rate_hz)
        shell = hook_outline_function(self.dynamics.swing_hook_yz, self.outline_rest_yz)
        points = np.asarray(shell.map(len(samples.time_s))(samples.x[:, :2].T))
        m = self.outline_rest_yz.shape[0]
        yz = points.reshape(2, len(samples.time_s), m)
        gaps = [np.min(np.hypot(yz[0] - bar[0], yz[1] - bar[1]), axis=1) for bar in self.bars_yz]
        surface = self.bar_radius_m + SHELL_RADIUS_M
        return samples.time_s, np.column_stack(gaps) - surface

    def shell_dips(
        self, solution: CollocationSolution, rate_hz: float, tolerance_m: float
    ) -> tuple[tuple[int, float], ...]:
        """Per segment where the sampled shell comes more than ``tolerance_m`` closer to a
        bar than the checks allow, or into a bar (a required gap under ``tolerance_m``: the
        release's own), the (segment, fraction) of its deepest sample."""
        if self.config.hook_clearance_m is None:
            return ()
        time_s, gaps = self.shell_gaps_m(solution, rate_hz)
        shortfall = np.max(self.required_shell_gap_m() - gaps, axis=1)
        h = float(solution.time_s[1] - solution.time_s[0])
        segment = np.minimum((time_s / h).astype(int), self.config.n_knots - 2)
        dips = []
        for k in np.unique(segment[(shortfall > tolerance_m) | (np.min(gaps, axis=1) < 0.0)]):
            inside = np.flatnonzero(segment == k)
            worst = inside[np.argmax(shortfall[inside])]
            dips.append((int(k), float(np.clip(time_s[worst] / h - k, 0.0, 1.0))))
        return tuple(dips)

    def with_shell_points(self, points: tuple[tuple[int, float], ...]) -> SwingProblem:
        """This problem with the shell's clearance also imposed at ``points``."""
        problem = SwingProblem(
            self.config, self.support, self.robot, self.dynamics, self.shell_points + points
        )
        problem.set_clearance_margin(self.clearance_margin_m)
        return problem

    def set_clearance_margin(self, margin_m: float) -> None:
        """Impose ``bar_clearance_m + margin_m`` at the check points from the next solve on."""
        self.clearance_margin_m = float(margin_m)
        self._lbg[self._clearance] = (self.config.bar_clearance_m + margin_m) ** 2

    def min_bar_distance_m(self, solution: CollocationSolution, rate_hz: float) -> float:
        """Smallest swing-hook-to-bar-centre distance over the plan sampled at ``rate_hz``."""
        q = solution.trajectory().resampled(rate_hz).x[:, :2]
        hook = np.asarray(self.dynamics.swing_hook_yz.map(len(q))(q.T)).T
        return float(min(np.min(np.linalg.norm(hook - bar, axis=1)) for bar in self.bars_yz))

    def _slopes(self, x: np.ndarray, u_nm: np.ndarray) -> np.ndarray:
        return np.asarray(self.dynamics.f.map(len(u_nm))(np.asarray(x).T, u_nm[None, :])).T

    def solve(
        self,
        guess: InitialGuess,
        fix_time_step: bool = False,
        relaxed: bool = False,
        warm: bool = False,
    ) -> CollocationSolution:
        """Run IPOPT from ``guess`` and collect the result.

        ``fix_time_step`` holds h at the guess's value (a fixed-duration sub-problem);
        ``relaxed`` imposes the state limits at the knots only and no bar clearance, an
        easier first stage for ``polish``; ``warm`` starts the full problem with IPOPT's
        warm-start options and zero multipliers (a guess already close to a solution).
        """
        x, u = np.asarray(guess.x, dtype=float), np.asarray(guess.u_nm, dtype=float)
        w0 = np.concatenate([[guess.time_step_s], x.ravel(), u])
        lbw, ubw = self._lbw.copy(), self._ubw.copy()
        if fix_time_step:
            lbw[0] = ubw[0] = np.clip(guess.time_step_s, lbw[0], ubw[0])
        args = {"x0": w0, "lbx": lbw, "ubx": ubw}
        if warm:
            zeros = {"lam_x0": np.zeros(w0.size), "lam_g0": np.zeros(self._n_g)}
            return self._run(self._warm, {**args, **zeros}, self._lbg, self._ubg)
        if relaxed:
            return self._run(self._cold, args, self._relaxed_lbg, self._relaxed_ubg)
        return self._run(self._cold, args, self._lbg, self._ubg)

    def polish(self, start: CollocationSolution) -> CollocationSolution:
        """Re-solve with free duration from ``start``'s primal-dual point (IPOPT warm start)."""
        if start.warm_start is None:
            raise ValueError("polish() needs a solution of this problem")
        w0, lam_x, lam_g = start.warm_start
        lam_g = np.concatenate([lam_g, np.zeros(self._n_g - lam_g.size)])  # added shell poses
        args = {"x0": w0, "lam_x0": lam_x, "lam_g0": lam_g, "lbx": self._lbw, "ubx": self._ubw}
        return self._run(self._warm, args, self._lbg, self._ubg)

    def _run(
        self, solver: cs.Function, args: dict, lbg: np.ndarray, ubg: np.ndarray
    ) -> CollocationSolution:
        c, n = self.config, self.config.n_knots
        begin = time.perf_counter()
        out = solver(lbg=lbg, ubg=ubg, **args)
        elapsed = time.perf_counter() - begin
        stats = solver.stats()
        w = np.asarray(out["x"]).ravel()
        h = float(w[0])
        x = w[1 : 1 + 4 * n].reshape(n, 4)
        u = w[1 + 4 * n : 1 + 5 * n]
        time_s = h * np.arange(n)
        integrated = np.asarray(out["g"]).ravel()[: self._n_defect]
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
            xdot=self._slopes(x, u),
            status=str(stats["return_status"]),
            success=bool(stats["success"]),
            iterations=int(stats["iter_count"]),
            solve_time_s=elapsed,
            cost=drake_cost(c, time_s, x, u),
            max_defect=float(np.max(np.abs(integrated)) * 3.0 / (2.0 * h)),
            warm_start=(w, np.asarray(out["lam_x"]).ravel(), np.asarray(out["lam_g"]).ravel()),
        )
