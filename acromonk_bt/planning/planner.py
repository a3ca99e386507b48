"""Plan one swing for one support arm: solve, verify on 1 kHz samples, judge."""

from __future__ import annotations

import dataclasses
import logging
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from acromonk_bt.errors import UsageError
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.collocation import (
    CollocationSolution,
    InitialGuess,
    SwingProblem,
    straight_line_guess,
)
from acromonk_bt.planning.config import TrajoptConfig
from acromonk_bt.planning.store import knot_splines, read_sidecar
from acromonk_bt.planning.verify import SAMPLE_RATE_HZ, PlanCheck, check_plan
from acromonk_bt.resources import resource_path

log = logging.getLogger(__name__)

# The hook can cut a bar's circle between two clearance checks, and its shell can dip
# between the shell's checks: per round, raise the groove's clearance at the checks by the
# shortfall seen on the 1 kHz samples (plus a step), add a shell check at the deepest
# sample of each segment that dips more than _SHELL_TOLERANCE_M under hook_clearance_m
# (or into a bar, where the release's own gap is the requirement),
# and re-solve from the last solution, until the samples keep both.
_CLEARANCE_ROUNDS = 8
_CLEARANCE_STEP_M = 2e-4
_SHELL_TOLERANCE_M = 5e-4


@dataclass(frozen=True, eq=False)
class PlanResult:
    """A solve, its sample checks and the initial guess it came from."""

    solution: CollocationSolution
    check: PlanCheck
    guess: str

    def problems(self) -> list[str]:
        """Why this plan must not be used (empty when it is good)."""
        c, chk = self.solution.config, self.check
        if not self.solution.success:
            return [
                f"IPOPT status {self.solution.status} (hint: check that xf is reachable within "
                "torque_limit_nm, state_limit and the time-step bounds)"
            ]
        found = []
        if chk.max_state_limit_ratio > 1.0:
            found.append(f"state at {chk.max_state_limit_ratio:.4f} of its limit between knots")
        if chk.peak_torque_nm > c.torque_limit_nm * (1.0 + 1e-9):
            found.append(f"peak torque {chk.peak_torque_nm:.4f} N m > {c.torque_limit_nm} N m")
        if chk.min_shell_gap_m is not None and chk.min_shell_gap_m < 0.0:
            found.append(
                f"hook shell {-chk.min_shell_gap_m * 1e3:.1f} mm inside a bar between the "
                "clearance checks"
            )
        if chk.min_bar_distance_m <= c.bar_clearance_m:
            found.append(
                f"swing hook {chk.min_bar_distance_m:.4f} m from a bar "
                f"(clearance {c.bar_clearance_m} m)"
            )
        return found


def plan_guess(config: TrajoptConfig, meta: dict[str, Any]) -> InitialGuess:
    """Another plan's splines (a sidecar, ``meta``) at ``config.n_knots`` equal steps over its
    duration, u on its first-order hold, the states shifted linearly in time so that they
    start at ``config.x0`` and end at ``config.xf``."""
    plan = knot_splines(meta)
    n = config.n_knots
    time_s = np.linspace(0.0, plan.duration_s, n)
    x = np.array([plan.state(t) for t in time_s])
    s = np.linspace(0.0, 1.0, n)[:, None]
    x += (1.0 - s) * (np.asarray(config.x0) - x[0]) + s * (np.asarray(config.xf) - x[-1])
    u_nm = np.array([plan.input(t) for t in time_s])
    if config.zero_initial_torque:
        u_nm[0] = 0.0
    h = np.clip(plan.duration_s / (n - 1), *config.time_step_bounds_s())
    return InitialGuess(float(h), x, u_nm)


def optimize(
    problem: SwingProblem, start_plan: tuple[str, dict[str, Any]] | None = None
) -> tuple[CollocationSolution, str]:
    """Two stages per configured straight-line guess, and the cheapest result.

    Stage 1 solves the relaxed problem (limits at the knots, no clearance) from the
    straight line, optionally with T held; stage 2 warm-starts the full problem (limits on
    the whole spline, clearance at and between the knots) from it with T free.
    With ``start_plan`` (a sidecar's file name and contents) the full problem is solved
    from that plan instead (``plan_guess``): its path already clears the bars, and relaxed
    from it the solve can leave for one that does not.
    The returned time and iterations are the totals over all IPOPT calls.
    """
    c = problem.config
    problem.set_clearance_margin(0.0)
    runs: list[CollocationSolution] = []
    if start_plan is not None:
        name, meta = start_plan
        runs.append(problem.solve(plan_guess(c, meta), warm=c.warm_start_from_plan))
        barrier = ", IPOPT's warm-start options" if c.warm_start_from_plan else ""
        return _clear_the_bars(problem, runs[-1], runs), (
            f"{name}'s splines at {c.n_knots} knots, the states shifted linearly onto x0 and "
            f"xf; the full problem with T free{barrier}"
        )
    finals = []
    for duration_s in c.initial_guess_durations_s:
        guess = straight_line_guess(c, duration_s)
        start = problem.solve(guess, fix_time_step=c.hold_initial_guess_duration, relaxed=True)
        runs += [start, problem.polish(start)]
        finals.append(runs[-1])
    solved = [i for i, s in enumerate(finals) if s.success]
    best = min(solved, key=lambda i: finals[i].cost) if solved else 0
    final = _clear_the_bars(problem, finals[best], runs)
    held = "held" if c.hold_initial_guess_duration else "free"
    guess = (
        f"straight line x0 -> xf, u = 0, over {c.initial_guess_durations_s[best]} s "
        f"(best of {list(c.initial_guess_durations_s)} s); relaxed solve with T {held}, "
        "then the full problem warm-started with T free"
    )
    return final, guess


def _clear_the_bars(
    problem: SwingProblem, final: CollocationSolution, runs: list[CollocationSolution]
) -> CollocationSolution:
    """Refine and re-solve until ``final``'s 1 kHz samples keep the groove's clearance and
    the shell's; time and iterations are the totals over ``runs`` (all IPOPT calls) and
    these re-solves."""
    c = problem.config
    for _ in range(_CLEARANCE_ROUNDS):
        if not final.success:
            break
        gap_m = c.bar_clearance_m - problem.min_bar_distance_m(final, SAMPLE_RATE_HZ)
        dips = problem.shell_dips(final, SAMPLE_RATE_HZ, _SHELL_TOLERANCE_M)
        if gap_m < 0.0 and not dips:
            break
        if dips:
            log.info("%s: shell checks added at %d dips", c.behavior, len(dips))
            problem = problem.with_shell_points(dips)
        if gap_m >= 0.0:
            problem.set_clearance_margin(problem.clearance_margin_m + gap_m + _CLEARANCE_STEP_M)
        runs.append(problem.polish(final))
        if not runs[-1].success:
            break
        final = runs[-1]
    final = dataclasses.replace(
        final,
        solve_time_s=sum(r.solve_time_s for r in runs),
        iterations=sum(r.iterations for r in runs),
    )
    return final


def _guess_sidecar(name: str, support: Support, plans_dir: str | Path | None) -> Path:
    """The guess plan ``name`` in ``plans_dir`` when it is there, else under trajectories/;
    refused when a symlink leads it out of the folder it was found in (the config already
    refuses absolute paths and '..')."""
    folders = [resource_path("trajectories")]
    if plans_dir is not None:
        folders.insert(0, Path(plans_dir))
    for folder in folders:
        path = folder / name
        if path.is_file():
            if not Path(os.path.realpath(path)).is_relative_to(os.path.realpath(folder)):
                raise UsageError(
                    f"initial_guess_plan_by_support.{support.value} = {name!r}",
                    f"a link out of {folder}",
                    "name a plan inside the plans folder or trajectories/",
                )
            return path
    return folders[-1] / name  # read_sidecar: no such plan sidecar


def plan_swing(
    config: TrajoptConfig,
    support: Support,
    robot: RobotModel | None = None,
    plans_dir: str | Path | None = None,
) -> PlanResult:
    """Solve ``config`` hanging from ``support`` and check it: from the straight lines, or
    from the plan its ``initial_guess_plan_by_support`` names (in ``plans_dir`` when it is
    there, else the shipped trajectories/: ZF hook_2's guess is the hook_1 plan just
    written, BF's the shipped mesh-scene plans, ZF hook_1's the authors')."""
    robot = robot if robot is not None else RobotModel(damping=config.damping)
    problem = SwingProblem(config, support, robot)
    name = (config.initial_guess_plan_by_support or {}).get(problem.support.value)
    start_plan = None
    if name is not None:
        start_plan = (name, read_sidecar(_guess_sidecar(name, support, plans_dir)))
    solution, guess = optimize(problem, start_plan)
    shell = problem.outline_rest_yz if config.hook_clearance_m is not None else None
    check = check_plan(
        solution.trajectory(),
        problem.config,
        robot.pinned(support),
        problem.bars_yz,
        shell_rest_yz=shell,
        bar_radius_m=problem.bar_radius_m,
    )
    return PlanResult(solution, check, guess)
