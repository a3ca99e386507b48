"""Argument helpers and table printing shared by the sub-commands."""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from acromonk_bt.errors import UsageError
from acromonk_bt.ladder import Ladder
from acromonk_bt.resources import default_urdf

if TYPE_CHECKING:
    from acromonk_bt.behaviors.loader import Mission
    from acromonk_bt.model import RobotModel


def add_model_argument(parser: argparse.ArgumentParser) -> None:
    """``--model PATH``: the robot URDF, the measured robot by default."""
    parser.add_argument(
        "--model",
        type=Path,
        default=default_urdf(),
        metavar="PATH",
        help="robot URDF (default: the measured models/urdf/acromonk.urdf)",
    )


def add_base_parameters_argument(parser: argparse.ArgumentParser) -> None:
    """``--base-parameters``: the robot of models/identified.yaml's ``inertial`` option."""
    parser.add_argument(
        "--base-parameters",
        action="store_true",
        help="the robot of models/identified.yaml's 'inertial' option instead of the URDF's "
        "inertials and dampings: the arms 'acromonk sysid --base-parameters' identified and "
        "the joints refitted on them, in the planner, the controllers, the EKF and (with "
        "--backend sim) the simulated scene (docs/fidelity.md; not the default)",
    )


def robot_model(args: argparse.Namespace, damping: bool = False) -> RobotModel:
    """The robot of ``--model`` (and ``--base-parameters``, when the command takes it)."""
    from acromonk_bt.model import RobotModel

    if not getattr(args, "base_parameters", False):
        return RobotModel(args.model, damping=damping)
    from acromonk_bt.identified import base_parameters_option

    arms, joints = base_parameters_option()
    return RobotModel(args.model, damping=damping, inertial=arms, joints=joints)


def scene_parameters(robot: RobotModel) -> dict[str, Any]:
    """``SceneConfig`` fields that simulate ``robot``: its URDF (``--model``) and its identified
    arms and joints (both None for the URDF's robot: the default scene's)."""
    return {"urdf_path": robot.urdf_path, "inertial": robot.inertial, "joints": robot.joints}


def seed(text: str) -> int:
    """argparse type of a random seed: numpy's generators take only non-negative integers."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid seed {text!r}: not an integer") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"invalid seed {value}: seeds are non-negative")
    return value


def print_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> None:
    """Print rows as an aligned plain-text table."""
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]
    line = "  ".join("-" * w for w in widths)
    print("  ".join(str(h).ljust(w) for h, w in zip(header, widths, strict=False)))
    print(line)
    for row in rows:
        print("  ".join(str(c).ljust(w) for c, w in zip(row, widths, strict=False)))


def parse_ladder(text: str) -> Ladder:
    """``--ladder 0,0.34,0.68``: bar positions in metres."""
    try:
        positions = tuple(float(v) for v in text.split(","))
    except ValueError:
        raise UsageError(
            f"--ladder {text}", "not a list of numbers", "e.g. --ladder 0,0.34,0.68,1.02"
        ) from None
    if len(positions) < 2 or not all(math.isfinite(y) for y in positions):
        raise UsageError(f"--ladder {text}", "needs at least two finite bar positions")
    return Ladder(positions, where="--ladder")


def parse_param(text: str) -> tuple[str, Any]:
    """``--param NAME=VALUE``: VALUE read as a YAML scalar (1.0 a number, pd a string)."""
    import yaml

    name, equals, value_text = text.partition("=")
    name = name.strip()
    if not equals or not name:
        raise UsageError(f"--param {text}", "needs NAME=VALUE", "e.g. --param pause_s=1.0")
    try:
        value = yaml.safe_load(value_text)
    except yaml.YAMLError:
        value = None
    if not isinstance(value, (str, int, float)) or isinstance(value, bool):
        raise UsageError(
            f"--param {text}", f"{value_text!r} is not a number or a name", "e.g. pause_s=1.0"
        )
    return name, value


def add_mission_arguments(parser: argparse.ArgumentParser) -> None:
    """What ``acromonk run`` and ``acromonk tree validate`` both take to check a mission."""
    parser.add_argument(
        "--controller",
        metavar="NAME",
        help="swing controller, the mission's 'controller' parameter (pd, tvlqr, ...; "
        "default: the mission's, pd for the shipped missions)",
    )
    parser.add_argument(
        "--recovery-controller",
        metavar="NAME",
        help="controller of the recovery swings (ZF, ZB from Z), the mission's "
        "'recovery_controller' parameter (default: the mission's, tvlqr for the shipped ones)",
    )
    parser.add_argument(
        "--param",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help="set one of the mission's params (repeatable; e.g. pause_s=1.0)",
    )
    parser.add_argument(
        "--ladder",
        metavar="Y0,Y1,...",
        help="bar positions in m, comma-separated, replacing the mission's ladder",
    )
    parser.add_argument(
        "--allow-dir",
        type=Path,
        action="append",
        default=[],
        metavar="DIR",
        help="a folder the mission may read plans and includes from, besides its own, "
        "trees/ and trajectories/ (repeatable)",
    )
    add_model_argument(parser)
    add_base_parameters_argument(parser)


def load_checked_mission(tree: Path, args: argparse.Namespace) -> tuple[Mission, RobotModel]:
    """The mission ``tree`` with the options of ``add_mission_arguments``, checked for the
    robot of ``--model``: the one validation ``run`` and ``tree validate`` share."""
    from acromonk_bt.behaviors.loader import load_mission

    ladder = parse_ladder(args.ladder) if args.ladder else None
    params = dict(parse_param(text) for text in args.param)
    overrides = {"controller": args.controller, "recovery_controller": args.recovery_controller}
    params.update({k: v for k, v in overrides.items() if v is not None})
    mission = load_mission(tree, params=params, ladder=ladder, allow_dirs=args.allow_dir)
    model = robot_model(args)
    mission.ladder.check_span(model.reach_m)
    return mission, model
