"""``acromonk sysid``: fit the scene's hook-on-bar and elbow damping to a robot log."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from acromonk_bt.cli import EXIT_OK
from acromonk_bt.commands.common import print_table
from acromonk_bt.errors import UsageError
from acromonk_bt.eval.logs import FORMATS, read_log
from acromonk_bt.eval.sysid import (
    FitOptions,
    identify,
    replay_of_swing,
    scene_damping,
    write_parameters,
)


def register(sub: argparse._SubParsersAction, help_text: str) -> None:
    parser = sub.add_parser(
        "sysid",
        help=help_text,
        description="Replay the measured elbow torques of one swing of LOG in the MuJoCo scene "
        "from the log's initial state, fit the two viscous dampings with SciPy's SHGO and print "
        "them with the RMS trajectory error before and after.",
    )
    parser.add_argument("log", type=Path, metavar="LOG", help="robot log (upstream/hardware/*.csv)")
    parser.add_argument("--format", choices=FORMATS, help="log format (default: detected)")
    parser.add_argument("--swing", type=int, default=0, help="which swing, from 0 (default 0)")
    parser.add_argument(
        "--window", type=float, metavar="S", help="fit only the swing's first S seconds"
    )
    parser.add_argument("--points", type=int, default=32, help="SHGO sampling points (32)")
    parser.add_argument("--iters", type=int, default=2, help="SHGO iterations (2)")
    parser.add_argument(
        "--write", type=Path, metavar="PATH", help="store the fit as scene parameters (YAML)"
    )
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.window is not None and not (math.isfinite(args.window) and args.window > 0.0):
        raise UsageError(f"--window {args.window}", "must be a positive number of seconds")
    if args.points < 4 or args.iters < 1:
        raise UsageError("--points/--iters", "need at least 4 points and 1 iteration")
    if args.write is not None and not args.write.parent.is_dir():
        raise UsageError(f"--write {args.write}", "the folder does not exist", "create it first")
    replay = replay_of_swing(read_log(args.log, args.format), args.swing).window(args.window)
    result = identify(
        replay, scene_damping(), FitOptions(n_points=args.points, iterations=args.iters)
    )
    if args.write is not None:
        write_parameters(args.write, result, str(args.log))
    if args.json:
        print(json.dumps(result.as_dict(), indent=2))
        return EXIT_OK
    print(
        f"{args.log}: swing {args.swing}, {replay.time_s.size} samples over "
        f"{result.window_s:.3f} s; {result.evaluations} replays in {result.wall_s:.1f} s"
    )
    b, a = result.before, result.after
    print_table(
        [
            "",
            "hook-bar damping N m s/rad",
            "elbow damping N m s/rad",
            "RMS pos rad",
            "RMS vel rad/s",
        ],
        [
            [
                "scene now",
                f"{b.hook_bar_nms_rad:.4f}",
                f"{b.elbow_nms_rad:.4f}",
                f"{result.rms_before[0]:.4f}",
                f"{result.rms_before[1]:.4f}",
            ],
            [
                "fitted",
                f"{a.hook_bar_nms_rad:.4f}",
                f"{a.elbow_nms_rad:.4f}",
                f"{result.rms_after[0]:.4f}",
                f"{result.rms_after[1]:.4f}",
            ],
        ],
    )
    if args.write is not None:
        print(f"wrote {args.write}")
    return EXIT_OK
