"""The committed plans (trajectories/<B>.<support>.csv + .yaml), checked without solving.

Limits and clearance at every 1 kHz sample, the collocation defects, the spline's dynamics
residual against its interpolation bound, and the cost against the Drake + SNOPT anchor.
"""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.collocation import SwingProblem, bar_positions_yz, drake_cost
from acromonk_bt.planning.config import (
    BEHAVIORS,
    authors_config_path,
    config_from_dict,
    default_config_path,
    load_config,
)
from acromonk_bt.planning.planner import plan_swing
from acromonk_bt.planning.store import knot_splines, read_sidecar
from acromonk_bt.planning.verify import check_plan, residual_bound
from acromonk_bt.resources import resource_path
from acromonk_bt.trajectory import Trajectory

PLANS = [(b, s) for b in BEHAVIORS for s in Support]
# Drake DirectCollocation + SNOPT from the authors' guesses, measured model, hook_1 (issue 4).
SNOPT_COST = {"ZB": 124.7, "ZF": 279.0, "BF": 186.1, "FB": 77.9}


@pytest.fixture(scope="module")
def robots() -> dict[bool, RobotModel]:
    """The model each plan was made with, by its config's ``damping``."""
    return {damping: RobotModel(damping=damping) for damping in (False, True)}


def _robot(robots: dict[bool, RobotModel], meta: dict) -> RobotModel:
    return robots[bool(meta["config"].get("damping", False))]


def _load(behavior: str, support: Support) -> tuple[Trajectory, dict]:
    stem = f"{behavior}.{support.value}"
    samples = Trajectory.from_csv(resource_path("trajectories", f"{stem}.csv"))
    return samples, read_sidecar(resource_path("trajectories", f"{stem}.yaml"))


@pytest.mark.parametrize(("behavior", "support"), PLANS)
def test_plan_solved_its_shipped_configuration(behavior: str, support: Support):
    samples, meta = _load(behavior, support)
    config = config_from_dict(meta["config"], "sidecar")
    assert meta["ipopt_status"] == "Solve_Succeeded"
    assert config == load_config(default_config_path(behavior)).for_support(support)
    assert meta["max_collocation_defect"] <= 1e-6
    np.testing.assert_allclose(samples.x0, config.x0, atol=1e-12)
    np.testing.assert_allclose(samples.xf, config.xf, atol=1e-12)
    assert samples.u_nm[0] == 0.0  # the authors' u(0) = 0
    step = np.diff(samples.time_s)
    assert np.all(np.abs(step - 1e-3) < 2e-6)  # 1 kHz (the last sample lands on T)
    splines = knot_splines(meta)
    assert samples.duration_s == pytest.approx(splines.duration_s, abs=1e-12)
    h = np.diff(splines.time_s)
    # IPOPT may leave a variable on its bound by up to its tolerance (the ZB plans' T sits
    # at 39 x min_time_step_s, h 1e-9 s under it)
    bound_tol_s = 1e-6
    assert np.allclose(h, h[0])
    h_lo, h_hi = config.time_step_bounds_s()  # BF: its duration's bounds over 39 intervals
    assert h_lo - bound_tol_s <= h[0] <= h_hi + bound_tol_s
    assert meta["cost"] == pytest.approx(
        drake_cost(config, splines.time_s, splines.x, splines.u_nm), rel=1e-12
    )


@pytest.mark.parametrize(("behavior", "support"), PLANS)
def test_samples_are_the_collocation_splines(behavior: str, support: Support, robots):
    samples, meta = _load(behavior, support)
    splines = knot_splines(meta)
    # the knot slopes are f(x_k, u_k): the spline Drake's DirectCollocation reconstructs
    pinned = _robot(robots, meta).pinned(support)
    for x, u, xdot in zip(splines.x, splines.u_nm, splines.xdot, strict=True):
        np.testing.assert_allclose(xdot, pinned.f(x, u), atol=1e-8)
    for t, x, u in zip(samples.time_s[::97], samples.x[::97], samples.u_nm[::97], strict=True):
        np.testing.assert_allclose(x, splines.state(t), atol=1e-12)
        assert u == pytest.approx(splines.input(t), abs=1e-12)


@pytest.mark.parametrize(("behavior", "support"), PLANS)
def test_limits_and_clearance_at_every_sample(behavior: str, support: Support, robots):
    samples, meta = _load(behavior, support)
    config = config_from_dict(meta["config"], "sidecar")
    assert np.all(np.abs(samples.x) <= np.asarray(config.state_limit))
    assert np.all(np.abs(samples.u_nm) <= config.torque_limit_nm)
    pinned = _robot(robots, meta).pinned(support)
    hook = np.array([pinned.frame_position(pinned.swing_hook, x[:2]) for x in samples.x])
    for bar in bar_positions_yz(config):
        assert np.min(np.linalg.norm(hook - bar, axis=1)) > config.bar_clearance_m
    # and the end state puts the swing hook near its target bar (the swing's purpose)
    target = bar_positions_yz(config)[0 if behavior.endswith("B") else 1]
    assert np.linalg.norm(hook[-1] - target) < 0.1


@pytest.mark.parametrize(("behavior", "support"), PLANS)
def test_dynamics_residual_is_the_collocation_interpolation_error(
    behavior: str, support: Support, robots
):
    """|d/dt x_spline - f| stays under the Lagrange remainder bound of a 3-point fit."""
    _, meta = _load(behavior, support)
    residual, bound = residual_bound(knot_splines(meta), _robot(robots, meta).pinned(support))
    # positions: the bound is exact (g''' is constant); 1e-3 covers the third differences
    assert np.all(residual <= bound * (1.0 + 1e-3) + 1e-9)
    reported = meta["checks"]["max_dynamics_residual"]
    np.testing.assert_allclose(np.max(residual, axis=0), reported, rtol=0.05)


@pytest.mark.parametrize("behavior", BEHAVIORS)
def test_costs_match_or_beat_drake_snopt(behavior: str):
    """The acceptance anchor: hook_1, the authors' settings, cost as Drake evaluates it, <=
    SNOPT's. Where the shipped plan has other settings (BF), the authors' config is solved."""
    path = authors_config_path(behavior)
    if path == default_config_path(behavior):
        cost = _load(behavior, Support.HOOK_1)[1]["cost"]
    else:
        result = plan_swing(load_config(path), Support.HOOK_1)
        assert result.solution.success and not result.problems()
        cost = result.solution.cost
    assert cost <= SNOPT_COST[behavior]


def test_rk4_rollout_is_reported():
    """An open-loop rollout of f under the plan's input: how far the plan is from physics."""
    for behavior, support in PLANS:
        _, meta = _load(behavior, support)
        error = np.asarray(meta["checks"]["rk4_final_error"])
        assert error.shape == (4,) and np.all(np.isfinite(error))
    # BF (40 knots, h ~ 0.11 s) ends within 0.1 rad and 0.3 rad/s of xf without feedback
    _, meta = _load("BF", Support.HOOK_1)
    assert np.all(np.abs(meta["checks"]["rk4_final_error"]) < [0.1, 0.1, 0.3, 0.3])


def test_check_plan_reports_a_hook_shell_inside_a_bar():
    """The 1 kHz shell check (what the clearance checks between knots can miss): the
    groove 1 cm past the bar ahead's centre puts the hook's shell 8 mm into that bar."""
    robot = RobotModel(damping=True)
    config = load_config(default_config_path("BF"))
    problem = SwingProblem(config, Support.HOOK_1, robot)
    pinned = robot.pinned(Support.HOOK_1)
    q = pinned.inverse_kinematics(np.array([0.35, 0.0]))
    x = np.tile(np.concatenate([q, [0.0, 0.0]]), (2, 1))
    still = Trajectory(np.array([0.0, 0.1]), x, np.zeros(2), np.zeros((2, 4)))
    with np.errstate(invalid="ignore"):  # a still plan: zero residual bounds
        check = check_plan(
            still,
            config,
            pinned,
            problem.bars_yz,
            shell_rest_yz=problem.outline_rest_yz,
            bar_radius_m=problem.bar_radius_m,
        )
        unchecked = check_plan(still, config, pinned, problem.bars_yz)
    assert check.min_shell_gap_m == pytest.approx(-0.0081, abs=0.001)
    assert unchecked.min_shell_gap_m is None


def test_the_refinement_chases_every_sample_inside_a_bar(monkeypatch):
    """A new shell check goes where the 1 kHz samples dip 0.5 mm under the required gap, and
    also where one is inside a bar by less: with the release's own gap the requirement (0.2
    mm here) a 0.3 mm shortfall would otherwise leave the shell 0.1 mm in the bar behind."""
    problem = SwingProblem(load_config(default_config_path("BF")), Support.HOOK_1)
    n = problem.config.n_knots
    h = 0.05
    time_s = np.arange(0.0, h * (n - 1), 1e-3)
    gaps = np.full((time_s.size, 2), 0.01)
    gaps[12, 0] = -1e-4  # segment 0, 0.1 mm inside the bar behind (0.3 mm short)
    gaps[130, 0] = 1e-4  # segment 2: 0.1 mm short, outside the bar
    gaps[520, 1] = 4e-3  # segment 10: 1 mm short of the bar ahead's 5 mm
    monkeypatch.setattr(problem, "shell_gaps_m", lambda solution, rate_hz: (time_s, gaps))
    monkeypatch.setattr(problem, "required_shell_gap_m", lambda: np.array([2e-4, 5e-3]))

    class Knots:
        time_s = h * np.arange(n)

    dips = problem.shell_dips(Knots(), 1000.0, 5e-4)
    assert [k for k, _ in dips] == [0, 10]
    assert dips[0][1] == pytest.approx(12e-3 / h)


@pytest.mark.parametrize("support", list(Support))
def test_bf_elbow_work_is_the_energy_change_plus_the_damping_loss(support: Support, robots):
    """What the BF plan's energy weight trades (trajectories/BF.yaml): the elbow's signed work
    u dq2 over the plan is the robot's energy change x0 -> xf plus what the joints' damping
    dissipates (Pinocchio, independent of the optimizer; 2 % for the 1 kHz quadrature and the
    spline's residual). The weight keeps it below the robot's 1.645 J per swing (Table IV,
    PD; flown, the swing and its catch add ~0.04 J: hook_1's 1.440 J plan, 1.476 J per
    single-swing trial); E = 0 spent 2.10 J, 1.89 J of it in damping."""
    samples, meta = _load("BF", support)
    pinned = _robot(robots, meta).pinned(support)
    x, u_nm, step_s = samples.x, samples.u_nm, np.diff(samples.time_s)
    mid = lambda a: (a[:-1] + a[1:]) / 2.0  # noqa: E731 (trapezoid rule)
    work_j = float(np.sum(mid(u_nm * x[:, 3]) * step_s))
    loss_j = float(np.sum(mid(x[:, 2:] ** 2 @ pinned.damping_nms_rad) * step_s))
    change_j = pinned.total_energy(samples.xf) - pinned.total_energy(samples.x0)
    assert work_j == pytest.approx(change_j + loss_j, rel=0.02)
    assert loss_j > 0.8 * work_j  # in this scene the damping is what the work pays for
    assert work_j < 1.645
