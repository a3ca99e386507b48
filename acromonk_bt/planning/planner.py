"""Plan one swing for one support arm: solve, verify on 1 kHz samples, judge."""

from __future__ import annotations

from dataclasses import dataclass

from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.collocation import (
    CollocationSolution,
    SwingProblem,
    straight_line_guess,
)
from acromonk_bt.planning.config import TrajoptConfig
from acromonk_bt.planning.verify import PlanCheck, check_plan


@dataclass(frozen=True, eq=False)
class PlanResult:
    """A solve, its sample checks and the initial guess it came from."""

    solution: CollocationSolution
    check: PlanCheck
    guess: str

    def problems(self) -> list[str]:
        """Why this plan must not be used (empty when it is good)."""
        c, chk = self.solution.config, self.check
        found = []
        if not self.solution.success:
            found.append(f"IPOPT status {self.solution.status}")
        if chk.max_state_limit_ratio > 1.0:
            found.append(f"state at {chk.max_state_limit_ratio:.4f} of its limit between knots")
        if chk.peak_torque_nm > c.torque_limit_nm * (1.0 + 1e-9):
            found.append(f"peak torque {chk.peak_torque_nm:.4f} N m > {c.torque_limit_nm} N m")
        if chk.min_bar_distance_m <= c.bar_clearance_m:
            found.append(
                f"swing hook {chk.min_bar_distance_m:.4f} m from a bar "
                f"(clearance {c.bar_clearance_m} m)"
            )
        return found


def plan_swing(
    config: TrajoptConfig, support: Support, robot: RobotModel | None = None
) -> PlanResult:
    """Solve ``config`` hanging from ``support`` from the default initial guess and check it."""
    robot = robot if robot is not None else RobotModel(damping=config.damping)
    problem = SwingProblem(config, support, robot)
    solution = problem.solve(straight_line_guess(config))
    check = check_plan(solution.trajectory(), config, robot.pinned(support), problem.bars_yz)
    return PlanResult(solution, check, "straight line x0 -> xf, u = 0")
