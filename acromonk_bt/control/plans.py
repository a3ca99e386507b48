"""Which shipped plan a swing follows, for the support arm that holds the bar.

The measured robot is asymmetric, so each support has its own plan
``trajectories/<behaviour>.<support>.csv``. The authors' approach instead flies the
hook_1 plan for both supports: pinned coordinates mean the same geometry for either
support, so it is kinematically right, only planned for the other arm's dynamics.
"""

from __future__ import annotations

from acromonk_bt.errors import UsageError
from acromonk_bt.model import Support
from acromonk_bt.resources import resource_path
from acromonk_bt.trajectory import Trajectory


def plan_support(support: Support, use_hook_1_plan_for_both: bool = False) -> Support:
    """The support whose plan (and, for model-based control, whose model) a swing uses."""
    return Support.HOOK_1 if use_hook_1_plan_for_both else Support(support)


def load_plan(
    behavior: str, support: Support, use_hook_1_plan_for_both: bool = False
) -> Trajectory:
    """The plan for ``behavior`` (ZB, ZF, BF, FB) hanging from ``support``.

    Raises ``UsageError`` naming the missing file and the plans that do exist.
    """
    try:
        planned_for = plan_support(support, use_hook_1_plan_for_both)
    except ValueError:
        names = ", ".join(s.value for s in Support)
        raise UsageError("plan", f"unknown support {support!r}", f"one of {names}") from None
    path = resource_path("trajectories", f"{behavior}.{planned_for.value}.csv")
    if not path.is_file():
        available = sorted(p.stem for p in path.parent.glob("*.csv"))
        raise UsageError(
            str(path),
            f"no {behavior} plan for support {planned_for.value}",
            f"available: {', '.join(available) or 'none'}; make it with `acromonk trajopt`",
        )
    return Trajectory.from_csv(path)
