"""Issue 15's second robot test beside the robot's own releases: every BR in the authors'
shared BF logs (the robot's elbow rate and shoulder from the torque's onset to the switch)
against BR from rest in the mesh scene and the default scene (the release node's +2.5 N m,
ideal sensors at 1 kHz; the switch on the true state), optionally with a lagging motor
and, as a third row, the mesh scene with gearbox play (``SceneConfig.gearbox``, read as its
encoder reads the rotor). Prints one row per release; --plot writes the traces beside
each other.

Run: .venv/bin/python benchmarks/bench_release.py [--upstream DIR] [--plot PNG]
     [--motor-dead-ms 7 --motor-lag-ms 2.5] [--play-mrad 10 --stiffness 1000 --gearbox-damping 0.2]
(a few seconds.)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from acromonk_bt.behaviors.actions import RELEASE_PROFILES  # noqa: E402
from acromonk_bt.errors import UsageError  # noqa: E402
from acromonk_bt.eval.logs import read_log  # noqa: E402
from acromonk_bt.eval.release import logged_back_releases, simulated_back_release  # noqa: E402
from acromonk_bt.identified import load_identified  # noqa: E402
from acromonk_bt.sim.backend import ActuatorConfig  # noqa: E402
from acromonk_bt.sim.scene import GearboxPlay, SceneConfig  # noqa: E402
from acromonk_bt.viz.fidelity import release_trace_figure  # noqa: E402
from acromonk_bt.viz.figures import save_figure  # noqa: E402

LOGS = ("BF_pd_5x", "BF_tvlqr_1x")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--upstream", type=Path, default=ROOT.parent.parent / "shared" / "reference" / "upstream"
    )
    parser.add_argument("--plot", type=Path, metavar="PNG", help="write the traces here")
    parser.add_argument("--motor-dead-ms", type=float, default=0.0, help="torque dead time")
    parser.add_argument("--motor-lag-ms", type=float, default=0.0, help="first-order lag")
    parser.add_argument("--play-mrad", type=float, help="gearbox play (full width)")
    parser.add_argument("--stiffness", type=float, default=300.0, help="gearbox N m/rad")
    parser.add_argument("--gearbox-damping", type=float, default=0.05, help="N m s/rad")
    args = parser.parse_args()
    if not (args.upstream / "hardware").is_dir():
        print(f"{args.upstream}: no hardware/ logs (give --upstream)", file=sys.stderr)
        return 2
    robot = [
        trace
        for name in LOGS
        for trace in logged_back_releases(
            read_log(args.upstream / "hardware" / f"{name}.csv"), name
        )
    ]
    motor = ActuatorConfig(
        time_constant_s=args.motor_lag_ms * 1e-3, latency_s=args.motor_dead_ms * 1e-3
    )
    lagging = args.motor_dead_ms > 0.0 or args.motor_lag_ms > 0.0
    sensors = load_identified().sensors
    scene = []
    variants = [
        ("mesh scene, as logged (encoder zero)", SceneConfig.mesh_scene(), True),
        ("default scene", SceneConfig(), False),
    ]
    if args.play_mrad is not None:
        try:
            gearbox = GearboxPlay(args.play_mrad * 1e-3, args.stiffness, args.gearbox_damping)
        except UsageError as error:
            print(f"--play-mrad/--stiffness: {error}", file=sys.stderr)
            return 2
        label = f"mesh, play {args.play_mrad:g} mrad, {args.stiffness:g} N m/rad"
        variants.insert(1, (label, SceneConfig.mesh_scene(gearbox=gearbox), True))
    for label, config, logged in variants:
        trace = simulated_back_release(
            config,
            label,
            actuator=motor if lagging else None,
            as_encoder_reads=config.gearbox is not None,
        )
        if logged:
            trace.x[:] = sensors.logged(trace.x)
        scene.append(trace)
    print(
        f"{'release':36s} {'switch s':>8s}  {'q1 at onset':>11s}  {'q1 drift':>8s}  "
        "state at the switch"
    )
    for trace in (*robot, *scene):
        x = trace.switch_x
        drift = x[0] - trace.x[0, 0]
        print(
            f"{trace.label:36s} {trace.time_s[trace.switch]:8.3f}  {trace.x[0, 0]:+11.3f}  "
            f"{drift:+8.3f}  ({x[0]:+.3f}, {x[1]:+.3f}, {x[2]:+.3f}, {x[3]:+.3f})"
        )
    if args.plot is not None:
        figure = release_trace_figure(
            [(t.label, t.time_s, t.x, t.switch) for t in robot],
            [(t.label, t.time_s, t.x, t.switch) for t in scene],
            RELEASE_PROFILES["BR"].velocity_threshold_rad_s,
            "BR: the robot's releases (grey; BF_pd_5x, BF_tvlqr_1x) and the scenes' from rest"
            + (
                f" (motor {args.motor_dead_ms:g} ms dead, {args.motor_lag_ms:g} ms lag)"
                if lagging
                else ""
            ),
        )
        save_figure(figure, args.plot)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
