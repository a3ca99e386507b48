"""Which plan a swing follows, for the support arm that holds the bar (and, on an irregular
ladder, for the gaps around the support bar).

The measured robot is asymmetric, so each support has its own plan
``trajectories/<behaviour>.<support>.csv``. The authors' approach instead flies the
hook_1 plan for both supports: pinned coordinates mean the same geometry for either
support, so it is kinematically right, only planned for the other arm's dynamics.

A swing from support bar k starts and ends at states that move with the gap behind
(bar k-1: where BF is released, the bar the planner avoids) and the gap ahead (bar k+1, the
target), so per-gap plans are keyed by both: ``<behaviour>.<behind>-<ahead>mm.<support>.csv``,
gaps rounded to the millimetre.
"""

from __future__ import annotations

from pathlib import Path

from acromonk_bt.errors import UsageError
from acromonk_bt.ladder import Ladder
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


def gap_plan_stem(behavior: str, behind_m: float, ahead_m: float) -> str:
    """``BF.300-450mm``: the plan name of ``behavior`` between gaps rounded to 1 mm."""
    return f"{behavior}.{round(behind_m * 1e3)}-{round(ahead_m * 1e3)}mm"


def gaps_by_bar(ladder: Ladder) -> dict[int, tuple[float, float]]:
    """(gap behind, gap ahead) in m of every bar with a bar on each side."""
    gaps = ladder.spacings_m()
    return {k: (float(gaps[k - 1]), float(gaps[k])) for k in range(1, ladder.n_bars - 1)}


def gap_plans_folder(value: str) -> Path:
    """A swing's ``gap_plans``: an absolute folder, or one relative to trajectories/."""
    path = Path(value)
    return path if path.is_absolute() else resource_path("trajectories", value)


def gap_plan_paths(
    folder: Path, behavior: str, ladder: Ladder, use_hook_1_plan_for_both: bool = False
) -> dict[tuple[int, Support], Path]:
    """The per-gap plan CSV for every (support bar, support) a swing can start from.

    Raises ``UsageError`` naming the first missing plan and the command that makes it.
    """
    paths = {}
    for bar, (behind_m, ahead_m) in gaps_by_bar(ladder).items():
        for support in Support:
            planned_for = plan_support(support, use_hook_1_plan_for_both).value
            stem = gap_plan_stem(behavior, behind_m, ahead_m)
            path = folder / f"{stem}.{planned_for}.csv"
            if not path.is_file():
                bars = ",".join(f"{y:g}" for y in ladder.bar_positions_m)
                raise UsageError(
                    str(path),
                    f"no {behavior} plan for bar {bar} ({behind_m:.3f} m gap behind, "
                    f"{ahead_m:.3f} m ahead) hanging from {planned_for}",
                    f"make it with `acromonk trajopt {behavior} --ladder {bars} --out {folder}`",
                )
            paths[bar, support] = path
    return paths
