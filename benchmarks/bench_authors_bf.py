"""Issue 15's third robot test as a campaign: the authors' BF plan, flown with their PD and
TVLQR in the mesh scene (``SceneConfig.mesh_scene``; flags swap its joints or hooks back to
the default's) from its release (+ N(0, sigma_BR0), sensor noise 0.025 on every channel),
lands >= 95 of 100 trials. Prints landed / trials per controller, the groove's nearest
approach to the target bar (median and range), for the misses where the groove was then and
at the end (along the ladder and up from the bar: short or long, above or below) and the
support groove's worst offset, and the commonest failure messages.

Run: .venv/bin/python benchmarks/bench_authors_bf.py [--trials 100] [--upstream DIR]
     [--urdf-joints] [--hand-made-hooks] [--base-parameters] [--start release|plan|robot]
     [--no-noise] [--identified FILE]
(one process: about 1 s per trial on this machine).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from acromonk_bt.errors import UsageError  # noqa: E402
from acromonk_bt.eval.authors_bf import CONTROLLERS, PLAN, fly_authors_bf  # noqa: E402
from acromonk_bt.hooks import HookGeometry  # noqa: E402
from acromonk_bt.identified import load_identified  # noqa: E402
from acromonk_bt.model import RobotModel  # noqa: E402
from acromonk_bt.sim.scene import SceneConfig  # noqa: E402
from acromonk_bt.trajectory import Trajectory  # noqa: E402

# The robot's 16 logged states at the BR switch, mean (docs/fidelity.md, Test 2), as logged.
ROBOT_BR_SWITCH_MEAN = np.array([-0.586, -1.947, -0.502, 1.430])

TARGET = 0.95  # issue 15: >= 95 of 100


def _along_up(offsets_mm: np.ndarray) -> str:
    """Median and range of (along the ladder, up) offsets from bar 2, mm (along < 0: short)."""
    along, up = offsets_mm[:, 0], offsets_mm[:, 1]
    return (
        f"{np.median(along):+.1f} ({along.min():+.1f}..{along.max():+.1f}) mm along, "
        f"{np.median(up):+.1f} ({up.min():+.1f}..{up.max():+.1f}) mm up"
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=100)
    parser.add_argument(
        "--upstream", type=Path, default=ROOT.parent.parent / "shared" / "reference" / "upstream"
    )
    parser.add_argument("--urdf-joints", action="store_true", help="the URDF's joints instead")
    parser.add_argument("--hand-made-hooks", action="store_true", help="the old capsule chain")
    parser.add_argument(
        "--base-parameters",
        action="store_true",
        help="the identified file's 'inertial' option (arms and joints) in the scene, the "
        "controllers and the EKF",
    )
    parser.add_argument(
        "--start",
        choices=("release", "plan", "robot"),
        default="release",
        help="the mean start: the scene's release (default), the plan's x0, or the robot's "
        "mean logged BR switch state (encoder zero removed)",
    )
    parser.add_argument(
        "--no-noise", action="store_true", help="no start spread and no sensor noise"
    )
    parser.add_argument(
        "--identified",
        type=Path,
        default=None,
        help="an identified-parameter file instead of models/identified.yaml (a candidate)",
    )
    args = parser.parse_args()
    if not (args.upstream / "trajectories" / "closed_loop").is_dir():
        print(f"{args.upstream}: no trajectories/closed_loop (give --upstream)", file=sys.stderr)
        return 2
    scene = SceneConfig.mesh_scene()
    if args.urdf_joints:
        scene = replace(scene, joints=None)
    if args.hand_made_hooks:
        scene = replace(scene, hook=HookGeometry(), contact=SceneConfig().contact)
    robot = RobotModel()
    if args.base_parameters:
        try:
            identified = load_identified(args.identified)
        except UsageError as error:
            print(error, file=sys.stderr)
            return 2
        if identified.inertial is None:
            print(f"{identified.path} has no 'inertial' option", file=sys.stderr)
            return 2
        joints = identified.inertial_joints if not args.urdf_joints else None
        scene = replace(scene, inertial=identified.inertial, joints=joints)
        robot = RobotModel(inertial=identified.inertial, joints=joints)
    start = {
        "release": None,
        "plan": Trajectory.from_upstream_csv(args.upstream / PLAN).x[0],
        "robot": load_identified(args.identified if args.base_parameters else None).sensors.true(
            ROBOT_BR_SWITCH_MEAN
        ),
    }[args.start]
    noise = {"sensor_std": 0.0, "start_std": np.zeros(4)} if args.no_noise else {}
    began = time.perf_counter()
    landings = fly_authors_bf(
        args.upstream,
        seeds=range(args.trials),
        scene=scene,
        robot=robot,
        start=start,
        **noise,
    )
    wall_s = time.perf_counter() - began
    print(
        f"authors' BF plan, {args.trials} trials per controller, scene: "
        f"{'URDF' if args.urdf_joints else 'identified'} joints, "
        f"{'hand-made' if args.hand_made_hooks else 'mesh'} hooks, "
        f"{'identified' if args.base_parameters else 'URDF'} inertials, from the "
        f"{args.start}{', no noise' if args.no_noise else ''} ({wall_s:.0f} s)"
    )
    print(f"{'controller':15s} {'landed':>8s}  target  nearest approach mm (median, min-max)")
    for controller in CONTROLLERS:
        rows = [r for r in landings if r.controller == controller]
        landed = sum(r.landed for r in rows)
        closest = np.array([r.closest_m for r in rows]) * 1e3
        verdict = "yes" if landed >= TARGET * len(rows) else "NO"
        print(
            f"{controller:15s} {landed:>4d}/{len(rows):<3d}  {verdict:6s}  "
            f"{np.median(closest):.1f} ({closest.min():.1f}-{closest.max():.1f})"
        )
        misses = [r for r in rows if not r.landed]
        if misses:
            near = np.array([r.closest_offset_m for r in misses]) * 1e3
            end = np.array([r.end_offset_m for r in misses]) * 1e3
            worst = np.array([r.support_worst_m for r in misses]) * 1e3
            print(
                f"    misses: groove at its nearest approach {_along_up(near)}; at the end "
                f"{_along_up(end)}; support groove's worst offset from bar 1 "
                f"{np.median(worst):.1f} ({worst.min():.1f}-{worst.max():.1f}) mm"
            )
        unseated = sum(r.mission_success for r in misses)
        if unseated:
            print(
                f"    {unseated} x the mission succeeded but the swing groove is not seated on "
                "bar 2 at the end (or the support let go of bar 1)"
            )
        off_groove = sum(r.landed and not r.support_seated for r in rows)
        if off_groove:
            print(
                f"    ({off_groove} of the landed: the support's bar rests off its groove at "
                "the end, in the hook)"
            )
        for message, count in Counter(
            r.message for r in misses if not r.mission_success
        ).most_common(2):
            print(f"    {count} x {message[:110]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
