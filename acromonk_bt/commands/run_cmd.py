"""``acromonk run``: fly a mission tree on a backend and report the paper's Table IV metrics."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path

from acromonk_bt.atomic import atomic_write
from acromonk_bt.behaviors.limits import MAX_TIME_S
from acromonk_bt.cli import EXIT_FAILURE, EXIT_INTERRUPTED, EXIT_OK
from acromonk_bt.commands.common import (
    add_mission_arguments,
    load_checked_mission,
    print_table,
    scene_parameters,
    seed,
)
from acromonk_bt.errors import UsageError
from acromonk_bt.estimation import Estimator, ImuPassThrough
from acromonk_bt.eval.logs import write_tick_log
from acromonk_bt.ladder import Ladder
from acromonk_bt.metrics import METRIC_KEYS, Metrics, format_metric, metric_heading
from acromonk_bt.model import RobotModel
from acromonk_bt.resources import resource_path
from acromonk_bt.runner import Outcome, Runner, RunResult
from acromonk_bt.viz.outputs import SUMMARY_NAME, RunOutputs, add_output_arguments

BACKENDS = ("sim", "hw")
ESTIMATORS = ("ekf", "imu")


def register(sub: argparse._SubParsersAction, help_text: str) -> None:
    parser = sub.add_parser(
        "run",
        help=help_text,
        description="Run a behaviour-tree mission and print success, bars advanced, recoveries "
        "and Table IV metrics per swing and in total; write <runs-dir>/<timestamp>/ with "
        "recording.rrd (rerun), joints.png and summary.json. Exit 0 on success, 1 on mission "
        "failure.",
    )
    parser.add_argument(
        "--tree",
        type=Path,
        default=resource_path("trees", "forward_5x.yaml"),
        metavar="FILE",
        help="mission YAML (default: trees/forward_5x.yaml)",
    )
    parser.add_argument(
        "--backend",
        choices=BACKENDS,
        default="sim",
        help="sim (MuJoCo, default) or hw (the qdd100 over CAN; needs --hw-config)",
    )
    parser.add_argument(
        "--hw-config",
        type=Path,
        metavar="PATH",
        help="hardware YAML for --backend hw (configs/robot.yaml; configs/virtual.yaml runs "
        "the real protocol against a simulated moteus)",
    )
    parser.add_argument(
        "--hw-log",
        type=Path,
        metavar="PATH",
        help="with --backend hw: the backend's own CSV of every command, reply and stop reason",
    )
    parser.add_argument(
        "--estimator",
        choices=ESTIMATORS,
        default="ekf",
        help="state estimator: the EKF over IMU and encoder (default), or the IMU "
        "pass-through the authors used",
    )
    parser.add_argument("--seed", type=seed, default=0, help="backend random seed (default 0)")
    parser.add_argument("--json", type=Path, metavar="PATH", help="write the report as JSON")
    parser.add_argument(
        "--log", type=Path, metavar="PATH", help="write every tick as CSV (for acromonk metrics)"
    )
    parser.add_argument(
        "--max-time", type=float, metavar="S", help="mission timeout in s (default: mission's)"
    )
    add_mission_arguments(parser)
    add_output_arguments(parser)
    parser.set_defaults(func=run)


def _make_backend(args: argparse.Namespace, ladder: Ladder, model: RobotModel):
    """The backend named by ``--backend``, configured for the mission's ladder."""
    if args.backend == "hw":
        from acromonk_bt.hw import load_hw_config, open_backend

        config = load_hw_config(args.hw_config)
        return open_backend(config, model=model, ladder=ladder, log_path=args.hw_log)
    # nothing in a run renders with MuJoCo (rerun draws): spare importing its OpenGL
    # bindings (glfw, ~0.1 s of start-up) unless the user asked for a GL backend
    os.environ.setdefault("MUJOCO_GL", "disable")
    from acromonk_bt.sim.backend import SimBackend, SimConfig
    from acromonk_bt.sim.scene import SceneConfig

    scene = SceneConfig(ladder=ladder, **scene_parameters(model))
    return SimBackend(SimConfig(scene=scene, seed=args.seed))


def _make_estimator(name: str, model: RobotModel) -> Estimator:
    """The EKF predicts with the damped model (the robot has the losses); or the pass-through."""
    if name == "ekf":
        from acromonk_bt.estimation.ekf import ImuEncoderEkf

        return ImuEncoderEkf(model.damped())
    return ImuPassThrough(model)


def _check_backend_arguments(args: argparse.Namespace) -> None:
    if args.backend == "hw" and args.hw_config is None:
        raise UsageError("--backend hw", "needs --hw-config PATH", "e.g. configs/virtual.yaml")
    if args.backend != "hw":
        for flag, value in (("--hw-config", args.hw_config), ("--hw-log", args.hw_log)):
            if value is not None:
                raise UsageError(flag, "only applies to --backend hw")


def run(args: argparse.Namespace) -> int:
    if args.max_time is not None and not (
        math.isfinite(args.max_time) and 0 < args.max_time <= MAX_TIME_S
    ):
        raise UsageError(
            f"--max-time {args.max_time}", f"must be a number of seconds in (0, {MAX_TIME_S:g}]"
        )
    _check_backend_arguments(args)
    mission, model = load_checked_mission(args.tree, args)
    for flag, path in (("--json", args.json), ("--log", args.log), ("--hw-log", args.hw_log)):
        if path is not None and not path.parent.is_dir():
            raise UsageError(f"{flag} {path}", "the folder does not exist", "create it first")
    outputs = RunOutputs.create(
        args.runs_dir, record=not args.no_record, spawn=args.spawn, simulated=args.backend == "sim"
    )
    try:
        backend = _make_backend(args, mission.ladder, model)
        runner = Runner(
            mission,
            backend,
            _make_estimator(args.estimator, model),
            model,
            max_time_s=args.max_time,
            recorder=outputs.recorder(backend),
        )
        outputs.prepare_figures()
        result = runner.run(seed=args.seed)
        print_summary(mission.name, result)
        write_json(outputs.folder / SUMMARY_NAME, result.report())
        outputs.finish(result, mission.name)
    finally:
        outputs.close()
    if args.json is not None:
        write_json(args.json, result.report())
    if args.log is not None:
        write_tick_log(args.log, result.log)
    if result.stop is not None:
        print(f"acromonk: run: {result.message}", file=sys.stderr)
        return result.stop.exit_code
    if result.outcome is Outcome.INTERRUPTED:
        return EXIT_INTERRUPTED
    return EXIT_OK if result.success else EXIT_FAILURE


def _metric_cells(m: Metrics) -> list[str]:
    return [format_metric(getattr(m, key)) for key in METRIC_KEYS]


def print_summary(name: str, result: RunResult) -> None:
    """The run as a table: one row per swing, then the totals."""
    print(
        f"mission {name}: {result.outcome.value} ({result.message}); bars advanced "
        f"{result.bars_advanced} (bar {result.start_bar} -> {result.final_bar}); "
        f"recoveries {result.recoveries}"
    )
    rows = [
        [
            str(i + 1),
            s.behavior + (" (recovery)" if s.recovery else ""),
            s.controller,
            s.support,
            "yes" if s.success else "no",
            *_metric_cells(m),
        ]
        for i, (s, m) in enumerate(zip(result.swings, result.swing_metrics, strict=True))
    ]
    assert result.totals is not None
    rows.append(["", "total", "", "", "yes" if result.success else "no"])
    rows[-1] += _metric_cells(result.totals)
    print_table(
        [
            "#",
            "swing",
            "controller",
            "support",
            "success",
            *map(metric_heading, METRIC_KEYS),
        ],
        rows,
    )


def write_json(path: Path, report: dict) -> None:
    """Write atomically: a temporary file beside ``path``, then a rename."""
    with atomic_write(path) as handle:
        json.dump(report, handle, indent=2)
        handle.write("\n")
