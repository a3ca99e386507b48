"""``acromonk trajopt BF [--support hook_1|hook_2] | all``: (re)plan the swings, write the files."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from acromonk_bt.commands.common import add_model_argument
from acromonk_bt.errors import UsageError
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.config import BEHAVIORS, default_config_path, load_config
from acromonk_bt.planning.planner import plan_swing
from acromonk_bt.planning.retarget import for_ladder_spacing
from acromonk_bt.planning.store import sidecar, write_plan
from acromonk_bt.resources import resource_path


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser(
        "trajopt",
        help="plan swings by direct collocation (CasADi + IPOPT)",
        description="Plan ZB, ZF, BF, FB for each support arm; writes <B>.<support>.csv/.yaml. "
        "A failed solve leaves existing files untouched and exits with code 2.",
    )
    parser.add_argument("behavior", choices=[*BEHAVIORS, "all"], help="swing to plan, or all")
    parser.add_argument(
        "--support",
        choices=[s.value for s in Support],
        help="plan for this support arm only (default: both)",
    )
    parser.add_argument(
        "--ladder-spacing",
        type=float,
        metavar="M",
        help="bar spacing in m (default: the config's); x0/xf at a bar move with it by IK",
    )
    parser.add_argument(
        "--config", type=Path, metavar="PATH", help="configuration YAML (one behaviour only)"
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=resource_path("trajectories"),
        metavar="DIR",
        help="output folder (default: the shipped trajectories/)",
    )
    add_model_argument(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    behaviors = list(BEHAVIORS) if args.behavior == "all" else [args.behavior]
    if args.config is not None and len(behaviors) > 1:
        raise UsageError("--config", "one configuration cannot plan all behaviours", "name one")
    supports = [Support(args.support)] if args.support else list(Support)
    configs = []
    for behavior in behaviors:
        config = load_config(args.config or default_config_path(behavior))
        if config.behavior != behavior:
            raise UsageError(
                str(args.config), f"configures {config.behavior}, not {behavior}", "match them"
            )
        configs.append(config)
    robots = {
        damping: RobotModel(args.model, damping=damping) for damping in {c.damping for c in configs}
    }
    jobs = []
    for config in configs:
        robot = robots[config.damping]
        for support in supports:
            own = config.for_support(support)
            if args.ladder_spacing is None:
                jobs.append((own, support))
                continue
            moved = for_ladder_spacing(own, args.ladder_spacing, robot.pinned(support))
            jobs.append((moved, support))
    failures = []
    for i, (config, support) in enumerate(jobs, start=1):
        label = f"[{i}/{len(jobs)}] {config.behavior} {support.value}"
        print(f"{label} ...", end=" ", flush=True)
        robot = robots[config.damping]
        result = plan_swing(config, support, robot, plans_dir=args.out)
        sol = result.solution
        summary = (
            f"{sol.status}, T = {sol.duration_s:.3f} s, cost = {sol.cost:.1f}, "
            f"{sol.iterations} iterations, {sol.solve_time_s:.2f} s"
        )
        problems = result.problems()
        if problems:
            print(f"FAILED ({summary})")
            failures.append(
                f"{config.behavior} {support.value}: {'; '.join(problems)} — files left untouched"
            )
            continue
        meta = sidecar(sol, result.check, robot.urdf_path, result.guess)
        try:
            csv_path, _ = write_plan(sol, meta, args.out)
        except OSError as exc:
            print("NOT WRITTEN")
            raise UsageError(
                str(args.out), f"cannot write the plan ({exc.strerror})", "pass --out DIR"
            ) from None
        print(f"{summary} -> {csv_path}")
    sys.stdout.flush()
    for failure in failures:
        print(f"acromonk: error: trajopt {failure}", file=sys.stderr)
    return 2 if failures else 0
