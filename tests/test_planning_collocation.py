"""Two quick solves reproducing the committed plans (BF hook_2: 6 s, hook_1 takes 20 s; ZF
hook_1 from the authors' plan); the rest is in slow tests."""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.collocation import SwingProblem, straight_line_guess
from acromonk_bt.planning.config import (
    BEHAVIORS,
    authors_config_path,
    default_config_path,
    load_config,
)
from acromonk_bt.planning.planner import plan_guess, plan_swing
from acromonk_bt.planning.store import read_sidecar
from acromonk_bt.planning.verify import residual_bound
from acromonk_bt.resources import resource_path
from acromonk_bt.trajectory import Trajectory


def test_bf_solve_reproduces_the_committed_plan():
    config = load_config(default_config_path("BF"))
    result = plan_swing(config, Support.HOOK_2)
    sol = result.solution
    assert sol.status == "Solve_Succeeded" and not result.problems()
    assert sol.max_defect <= 1e-6
    meta = read_sidecar(resource_path("trajectories", "BF.hook_2.yaml"))
    assert sol.cost == pytest.approx(meta["cost"], rel=1e-6)
    assert sol.duration_s == pytest.approx(meta["duration_s"], rel=1e-6)
    # the defect really is Drake's: xdot_c - f(x_c, u_c) at each midpoint
    f = RobotModel(damping=config.damping).pinned(Support.HOOK_2).f
    h = sol.time_s[1]
    xa, xb, fa, fb = sol.x[:-1], sol.x[1:], sol.xdot[:-1], sol.xdot[1:]
    xc = (xa + xb) / 2 + h / 8 * (fa - fb)
    uc = (sol.u_nm[:-1] + sol.u_nm[1:]) / 2
    xdot_c = 1.5 / h * (xb - xa) - (fa + fb) / 4
    defects = xdot_c - np.array([f(x, u) for x, u in zip(xc, uc, strict=True)])
    assert np.max(np.abs(defects)) <= 1e-6


def test_zf_hook_1_solves_from_the_authors_plan_and_reproduces_the_committed_plan():
    """The authors' ZF plan, its ends moved onto our x0 and xf, starts the full problem with
    IPOPT's warm-start options (trajectories/ZF.yaml): T free in 1.5-8 s, no knot bound."""
    config = load_config(default_config_path("ZF")).for_support("hook_1")
    authors = read_sidecar(resource_path("trajectories", "ZF.authors_plan.yaml"))
    guess = plan_guess(config, authors)
    np.testing.assert_allclose(guess.x[[0, -1]], [config.x0, config.xf], atol=1e-12)
    # the authors' 3.01 s over 39 intervals, inside the duration's bounds
    assert guess.time_step_s * (config.n_knots - 1) == pytest.approx(authors["duration_s"])
    result = plan_swing(config, Support.HOOK_1)
    sol = result.solution
    assert sol.status == "Solve_Succeeded" and not result.problems()
    assert sol.max_defect <= 1e-6 and sol.iterations < 300
    meta = read_sidecar(resource_path("trajectories", "ZF.hook_1.yaml"))
    assert sol.cost == pytest.approx(meta["cost"], rel=1e-6)
    assert sol.duration_s == pytest.approx(meta["duration_s"], rel=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize("behavior", BEHAVIORS)
@pytest.mark.parametrize("support", list(Support))
def test_every_swing_solves_from_the_default_guess(behavior: str, support: Support):
    config = load_config(default_config_path(behavior))
    result = plan_swing(config, support)
    assert result.solution.status == "Solve_Succeeded" and not result.problems()
    assert result.solution.max_defect <= 1e-6
    meta = read_sidecar(resource_path("trajectories", f"{behavior}.{support.value}.yaml"))
    assert result.solution.cost == pytest.approx(meta["cost"], rel=1e-4)


@pytest.mark.slow
def test_residual_shrinks_like_h_cubed():
    """Halving h (39 knots) cuts the spline's dynamics residual by about 2^3 (the authors'
    undamped BF settings)."""
    config = load_config(authors_config_path("BF"))
    pinned = RobotModel().pinned(Support.HOOK_1)
    worst = []
    for n_knots in (20, 39):
        c = config.replace(n_knots=n_knots, min_time_step_s=0.1 * 19 / (n_knots - 1))
        problem = SwingProblem(c, Support.HOOK_1)
        start = problem.solve(straight_line_guess(c, 2.0), relaxed=True)
        sol = problem.polish(start)
        assert sol.success
        residual, _ = residual_bound(sol.trajectory(), pinned)
        worst.append(np.max(residual, axis=0))
    assert np.all(worst[1] < worst[0] / 4.0)


def _elbow_work_j(plan: Trajectory) -> float:
    """The signed work u dq2 over a plan's 1 kHz samples (trapezoid rule), J."""
    power_w = plan.u_nm * plan.x[:, 3]
    return float(np.sum((power_w[:-1] + power_w[1:]) / 2.0 * np.diff(plan.time_s)))


@pytest.mark.slow
def test_the_energy_weight_buys_elbow_work_with_joint_speed():
    """trajectories/BF.yaml: the same problem without the weight on the elbow's work (E = 0,
    same ends, same start) swings the elbow harder (9.0 rad/s, the shipped plan 5.2) and
    spends 2.03 J, against the shipped plan's 1.44 J (hook_1): the damping's dissipation,
    not u^2, is what the work pays for."""
    config = load_config(default_config_path("BF"))
    unweighted = plan_swing(config.replace(energy_weight=0.0), Support.HOOK_1)
    assert unweighted.solution.success and not unweighted.problems()
    shipped = Trajectory.from_csv(resource_path("trajectories", "BF.hook_1.csv"))
    plain = unweighted.solution.trajectory().resampled(1000.0)
    assert _elbow_work_j(plain) > _elbow_work_j(shipped) + 0.4
    assert np.max(np.abs(plain.x[:, 3])) > np.max(np.abs(shipped.x[:, 3])) + 2.0
