"""``acromonk trajopt BF [--support hook_1|hook_2] | all``: (re)plan the swings, write the files.

``--ladder`` plans the forward swings for every support bar of an irregular ladder, one plan
per (gap behind, gap ahead) pair, BF from the release state the contact scene measures there.
``all`` (without ``--ladder``, ``--ladder-spacing``) re-makes every shipped plan: the atomic
swings, the plans a mission keeps with its own config in its folder (forward_5x_flow's BF,
into ``OUT/<folder>/``), then the per-gap plans of every shipped mission whose swings fly
``gap_plans`` (into ``OUT/<gap_plans>/``).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path, PurePosixPath
from typing import Any

import numpy as np

from acromonk_bt.behaviors.loader import load_mission, mission_ladder
from acromonk_bt.commands.common import (
    add_base_parameters_argument,
    add_model_argument,
    parse_ladder,
    robot_model,
    scene_parameters,
)
from acromonk_bt.control.plans import gap_plan_stem, gaps_by_bar
from acromonk_bt.errors import UsageError
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.config import BEHAVIORS, TrajoptConfig, default_config_path, load_config
from acromonk_bt.planning.planner import plan_swing
from acromonk_bt.planning.retarget import AUTHORS_PACE, for_gaps, for_ladder_spacing
from acromonk_bt.planning.store import sidecar, write_plan
from acromonk_bt.resources import resource_path

_RELEASE_SEEDS = range(5)


def register(sub: argparse._SubParsersAction, help_text: str) -> None:
    parser = sub.add_parser(
        "trajopt",
        help=help_text,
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
        "--ladder",
        metavar="TREE|Y0,Y1,...",
        help="plan BF/ZF (all: both) for every support bar of this ladder (a mission file's, "
        "or bar positions in m): <B>.<behind>-<ahead>mm.<support>.csv, BF from the release "
        "state measured in the contact scene at that gap",
    )
    parser.add_argument(
        "--pause",
        type=float,
        default=1.0,
        metavar="S",
        help="with --ladder: rest in B before the measured BR (default 1.0, the missions' "
        "pause_s; all: each ladder mission's own pause_s)",
    )
    parser.add_argument(
        "--fast",
        action="store_true",
        help="with --ladder: solve each plan from the shipped 0.34 m plan of its behaviour and "
        "arm, T free in the config's duration bounds (all: missions with gap_plan_pace: fast)",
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
    add_base_parameters_argument(parser)
    parser.set_defaults(func=run)


def _ladder(text: str) -> Ladder:
    """``--ladder``: a mission file's ladder, or comma-separated bar positions."""
    if Path(text).suffix in (".yaml", ".yml"):
        return mission_ladder(text)
    return parse_ladder(text)


Job = tuple[TrajoptConfig, Support, str, dict[str, Any], Path]


def _gap_jobs(
    ladder: Ladder,
    pause_s: float,
    out: Path,
    configs: list[TrajoptConfig],
    supports: list[Support],
    robots: dict[bool, RobotModel],
    where: str,
    fast: bool = False,
    shipped_folder: str | None = None,
) -> list[Job]:
    """One job per forward swing, gap pair (rounded to 1 mm) and support of ``ladder``;
    ``fast``: each from the shipped 0.34 m plan of its behaviour and arm (retarget.for_gaps),
    or from the mission's own shipped plan of that name (``shipped_folder``, for ``all``)."""
    if not (math.isfinite(pause_s) and pause_s >= 0.0):
        raise UsageError(f"--pause {pause_s}", "must be >= 0 s")
    ladder.check_span(robots[configs[0].damping].reach_m)
    pairs = sorted({(round(b, 3), round(a, 3)) for b, a in gaps_by_bar(ladder).values()})
    if not pairs:
        raise UsageError(where, "no bar has a bar on each side")
    jobs = []
    for config in configs:
        robot = robots[config.damping]
        for behind_m, ahead_m in pairs:
            for support in supports:
                x0, note = None, {}
                if config.behavior == "BF":
                    x0, note = _release(robots[False], pause_s, behind_m, ahead_m, support)
                name = gap_plan_stem(config.behavior, behind_m, ahead_m)
                guess = (
                    _first_guess(config.behavior, support, name, shipped_folder) if fast else None
                )
                own = for_gaps(
                    config.for_support(support),
                    behind_m,
                    ahead_m,
                    robot.pinned(support),
                    x0,
                    guess_plan=guess,
                )
                jobs.append((own, support, name, note, out))
    return jobs


def _first_guess(behavior: str, support: Support, name: str, shipped_folder: str | None) -> str:
    """A fast per-gap plan's first start: the shipped plan of that name in ``shipped_folder``
    (``all`` re-makes it from itself: the same plan while its config and checks hold, BF
    0.45 -> 0.30 m hook_1 in 20 iterations, and it converges from nothing else), else the arm's
    shipped 0.34 m plan."""
    own = f"{name}.{support.value}.yaml"
    if shipped_folder is not None and resource_path("trajectories", shipped_folder, own).is_file():
        return f"{shipped_folder}/{own}"
    return f"{behavior}.{support.value}.yaml"


def shipped_gap_missions() -> list[tuple[Path, str]]:
    """(tree, gap_plans folder under trajectories/) of every shipped mission whose swings
    fly per-gap plans (the loader resolves the folder; ``all`` writes it under ``--out``)."""
    shipped = resource_path("trajectories")
    found = []
    for tree in sorted(resource_path("trees").glob("*.yaml")):
        folders = {
            Path(spec.params["gap_plans"]).relative_to(shipped).as_posix()
            for spec in load_mission(tree).root.walk()
            if spec.params.get("gap_plans")
        }
        found += [(tree, folder) for folder in sorted(folders)]
    return found


def _shipped_gap_jobs(
    args: argparse.Namespace,
    configs: list[TrajoptConfig],
    supports: list[Support],
    robots: dict[bool, RobotModel],
) -> list[Job]:
    """``all``: the per-gap BF and ZF plans of every shipped ladder mission, BF from the
    release after the mission's own ``pause_s`` (``--pause`` where it has none)."""
    forward = [c for c in configs if c.behavior in ("BF", "ZF")]
    jobs = []
    for tree, folder in shipped_gap_missions():
        mission = load_mission(tree)
        pause_s = float(mission.params.get("pause_s", args.pause))
        fast = mission.params.get("gap_plan_pace") == "fast"
        out = args.out / folder
        jobs += _gap_jobs(
            mission.ladder,
            pause_s,
            out,
            forward,
            supports,
            robots,
            str(tree),
            fast,
            shipped_folder=folder,
        )
    return jobs


def _shipped_config_jobs(
    args: argparse.Namespace,
    configs: list[TrajoptConfig],
    supports: list[Support],
) -> list[Job]:
    """``all``: the plans a mission keeps in its own folder beside their config
    (``trajectories/<folder>/<behaviour>.yaml`` and ``<behaviour>.<support>.csv``, e.g.
    forward_5x_flow's BF), into ``--out``/<folder>. A config without its plans beside it
    (``authors/``: settings only) makes none."""
    jobs = []
    planned = {c.behavior for c in configs}
    for path in sorted(resource_path("trajectories").glob("*/*.yaml")):
        if path.stem not in planned:  # sidecars and per-gap plans are named otherwise
            continue
        shipped = [s for s in supports if path.with_name(f"{path.stem}.{s.value}.csv").is_file()]
        if not shipped:
            continue
        config = load_config(path)
        out = args.out / path.parent.name
        jobs += [(config.for_support(s), s, config.behavior, {}, out) for s in shipped]
    return jobs


def _spacing_jobs(
    args: argparse.Namespace,
    configs: list[TrajoptConfig],
    supports: list[Support],
    robots: dict[bool, RobotModel],
) -> list[Job]:
    """One job per behaviour and support, on the config's ladder or ``--ladder-spacing``."""
    jobs = []
    for config in configs:
        robot = robots[config.damping]
        for support in supports:
            own = config.for_support(support)
            if args.ladder_spacing is not None:
                own = for_ladder_spacing(own, args.ladder_spacing, robot.pinned(support))
            jobs.append((own, support, config.behavior, {}, args.out))
    return jobs


def _release(
    robot: RobotModel, pause_s: float, behind_m: float, ahead_m: float, support: Support
) -> tuple[np.ndarray, dict[str, Any]]:
    """BF's x0 at this gap behind: the release state the contact scene (simulating
    ``robot``) measures, and how."""
    from acromonk_bt.eval.release import release_state  # imports MuJoCo: only when needed
    from acromonk_bt.sim.scene import SceneConfig

    scene = SceneConfig(**scene_parameters(robot))
    x0 = release_state(robot, behind_m, ahead_m, support, pause_s, _RELEASE_SEEDS, scene=scene)
    print(f"release state {support.value}, {behind_m:.3f} m behind: {np.round(x0, 4).tolist()}")
    note = {
        "x0_measured": f"acromonk_bt.eval.release.release_state: BR from rest in B after "
        f"{pause_s} s, mean ground truth of seeds {list(_RELEASE_SEEDS)}",
    }
    return x0, note


def _from_other_arm(
    config: TrajoptConfig, support: Support, name: str, note: dict[str, Any], out: Path
) -> Job | None:
    """A fast per-gap plan that did not converge: the job again, queued last, from the next
    guess after its first (``_first_guess``): the arm's shipped 0.34 m plan, the other arm's
    plan for the same gaps (when written by then; BF 0.45 -> 0.30 m hook_1 converged so from
    the 1.93 s plans, and from nothing since the energy-weighted ones), the other arm's
    shipped plan, then the straight line at the authors' pace (ZF 0.30 -> 0.58 m hook_2
    converges only so). None when none is left or for other jobs."""
    if not config.warm_start_from_plan or name == config.behavior:  # not a fast per-gap job
        return None
    other = next(s for s in Support if s != support).value
    per_gap = f"{name}.{other}.yaml"
    guess = (config.initial_guess_plan_by_support or {}).get(support.value)
    guesses: list[str | None] = [f"{config.behavior}.{support.value}.yaml"]
    if guess is not None and PurePosixPath(guess).name == f"{name}.{support.value}.yaml":
        guesses.insert(0, guess)  # the shipped plan itself (all)
    if (out / per_gap).is_file():  # else that arm failed too, or was not planned
        guesses.append(per_gap)
    guesses += [f"{config.behavior}.{other}.yaml", None]  # None: the straight line
    if guess not in guesses[:-1]:
        return None
    after = guesses[guesses.index(guess) + 1]
    pace = (
        AUTHORS_PACE if after is None else {"initial_guess_plan_by_support": {support.value: after}}
    )
    again = config.replace(**pace)
    return again, support, name, note, out


def run(args: argparse.Namespace) -> int:
    if args.ladder is not None:
        if args.behavior in ("ZB", "FB"):
            raise UsageError(
                f"--ladder {args.ladder}",
                f"{args.behavior} is not re-made for the contact scene",
                "plan BF or ZF (all: both) per gap",
            )
        behaviors = ["BF", "ZF"] if args.behavior == "all" else [args.behavior]
    else:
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
        damping: robot_model(args, damping=damping)
        for damping in {c.damping for c in configs} | {False}
    }
    if args.ladder is not None:
        if args.ladder_spacing is not None:
            raise UsageError("--ladder-spacing", "cannot be combined with --ladder", "give one")
        where = f"--ladder {args.ladder}"
        ladder = _ladder(args.ladder)
        jobs = _gap_jobs(ladder, args.pause, args.out, configs, supports, robots, where, args.fast)
    else:
        jobs = _spacing_jobs(args, configs, supports, robots)
        if args.behavior == "all" and args.ladder_spacing is None:
            jobs += _shipped_config_jobs(args, configs, supports)
            jobs += _shipped_gap_jobs(args, configs, supports, robots)
    failures = []
    for i, (config, support, name, note, out) in enumerate(jobs, start=1):
        label = f"[{i}/{len(jobs)}] {name} {support.value}"
        print(f"{label} ...", end=" ", flush=True)
        robot = robots[config.damping]
        result = plan_swing(config, support, robot, plans_dir=out)
        sol = result.solution
        summary = (
            f"{sol.status}, T = {sol.duration_s:.3f} s, cost = {sol.cost:.1f}, "
            f"{sol.iterations} iterations, {sol.solve_time_s:.2f} s"
        )
        problems = result.problems()
        if problems:
            retry = _from_other_arm(config, support, name, note, out)
            print(f"FAILED ({summary}){'; tried again last, from the next guess' if retry else ''}")
            if retry is not None:
                jobs.append(retry)
            else:
                failures.append(
                    f"{name} {support.value}: {'; '.join(problems)} — files left untouched"
                )
            continue
        meta = {**sidecar(sol, result.check, robot.urdf_path, result.guess), **note}
        if args.base_parameters:
            meta["model"] = "models/identified.yaml 'inertial' option (--base-parameters)"
        try:
            out.mkdir(parents=True, exist_ok=True)
            csv_path, _ = write_plan(sol, meta, out, name)
        except OSError as exc:
            print("NOT WRITTEN")
            raise UsageError(
                str(out), f"cannot write the plan ({exc.strerror})", "pass --out DIR"
            ) from None
        print(f"{summary} -> {csv_path}")
    sys.stdout.flush()
    for failure in failures:
        print(f"acromonk: error: trajopt {failure}", file=sys.stderr)
    return 2 if failures else 0
