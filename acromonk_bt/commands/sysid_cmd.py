"""``acromonk sysid``: fit the elbow's armature, friction and torque scale and the hook-on-bar
damping to robot logs, and validate on logs the fit did not use."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from acromonk_bt.cli import EXIT_OK
from acromonk_bt.commands.base_parameters_cmd import run_base_parameters
from acromonk_bt.commands.common import print_table, seed
from acromonk_bt.errors import UsageError
from acromonk_bt.eval.base_parameters import CUTOFF_HZ
from acromonk_bt.eval.sysid import (
    FITTED,
    NO_INERTIAL_CORRECTION,
    WINDOW_S,
    FitOptions,
    PlanarDynamics,
    Replay,
    SysidResult,
    WindowError,
    identify,
    parameter_matrix,
    replays_of,
    simulate,
    simulate_in_scene,
    trajectory_error,
    window_errors,
)
from acromonk_bt.identified import JointParameters, load_identified, write_identified
from acromonk_bt.model import RobotModel, Support


def register(sub: argparse._SubParsersAction, help_text: str) -> None:
    parser = sub.add_parser(
        "sysid",
        help=help_text,
        description="Replay the first swing of each LOG from the logged state at its release "
        "switch with the logged elbow torque, in the pinned model, and fit the elbow's "
        "armature, viscous and Coulomb friction and torque scale and the hook-on-bar damping "
        "jointly over the LOGs with SciPy's differential evolution; print the RMS error of "
        "every log (fitted and --hold-out) before and after.",
    )
    parser.add_argument("logs", type=Path, nargs="+", metavar="LOG", help="logs to fit on")
    parser.add_argument(
        "--hold-out", type=Path, nargs="+", default=[], metavar="LOG", help="logs to validate on"
    )
    parser.add_argument(
        "--start",
        type=Path,
        metavar="YAML",
        help="parameters to compare with (default: the URDF's dampings, no armature/friction)",
    )
    parser.add_argument("--population", type=int, default=8, help="DE population per parameter")
    parser.add_argument("--generations", type=int, default=30, help="DE generations (30)")
    parser.add_argument("--seed", type=seed, default=0, help="DE seed (0)")
    parser.add_argument("--write", type=Path, metavar="PATH", help="store the fit (YAML)")
    parser.add_argument(
        "--plots", type=Path, metavar="DIR", help="a PNG per log: logged against replayed states"
    )
    parser.add_argument(
        "--scene",
        action="store_true",
        help="also replay the fit in the MuJoCo contact scene (slower) and print its error",
    )
    parser.add_argument(
        "--inertial",
        action="store_true",
        help="also fit corrections to the URDF's inertial parameters (link 2's first moment, "
        "the support arm's gravity moment: scale and turn); reported only, not written",
    )
    parser.add_argument(
        "--arms",
        action="store_true",
        help="replay on the arms of the 'inertial' option (of the --start file, or the shipped "
        "one) and start from that option's joints; reported only, not written",
    )
    parser.add_argument(
        "--base-parameters",
        action="store_true",
        help="instead: identify both arms' inertial parameters, the elbow's armature and "
        "losses and the hook-on-bar loss by weighted least squares on inverse dynamics over "
        "every swing of the LOGs (no replay); --write adds them as the 'inertial' option of "
        "the --start file (the shipped one by default)",
    )
    parser.add_argument(
        "--cutoff-hz",
        type=float,
        default=CUTOFF_HZ,
        help=f"--base-parameters: the zero-phase low-pass before differentiating ({CUTOFF_HZ:g})",
    )
    parser.add_argument("--json", action="store_true", help="print the result as JSON")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    if args.base_parameters and (args.inertial or args.scene or args.arms):
        raise UsageError(
            "--base-parameters with --inertial/--scene/--arms",
            "the regression replays nothing",
            "replay its result with 'acromonk sysid' on a file it wrote",
        )
    for flag, folder in (("--write", args.write and args.write.parent), ("--plots", args.plots)):
        if folder is not None and not folder.is_dir():
            raise UsageError(f"{flag} {folder}", "the folder does not exist", "create it first")
    if args.base_parameters:
        return run_base_parameters(
            args.logs, args.hold_out, args.cutoff_hz, args.start, args.write, args.plots, args.json
        )
    if args.population < 2 or args.generations < 1:
        raise UsageError("--population/--generations", "need at least 2 and 1")
    if args.inertial and (args.write is not None or args.scene):
        raise UsageError(
            "--inertial with --write/--scene",
            "the inertial corrections are not read by the scene, planner or controllers yet",
            "fit without --inertial to write a parameter file or replay in the scene",
        )
    if args.arms and (args.inertial or args.write is not None or args.scene):
        raise UsageError(
            "--arms with --inertial/--write/--scene",
            "the option's joints belong to its arms, which the scene and --write's 'joints' "
            "do not carry",
            "replay on the arms alone, or fit without --arms",
        )
    model, start = RobotModel(), JointParameters.urdf()
    if args.arms:
        option = load_identified(args.start)
        if option.inertial is None or option.inertial_joints is None:
            raise UsageError(f"--arms {option.path}", "the file has no 'inertial' option")
        model, start = RobotModel(inertial=option.inertial), option.inertial_joints
    elif args.start:
        start = load_identified(args.start).joints
    fit_on, held_out = replays_of(args.logs), replays_of(args.hold_out)
    result = identify(
        fit_on,
        held_out,
        start,
        FitOptions(population=args.population, generations=args.generations, seed=args.seed),
        model=model,
        inertial=args.inertial,
    )
    everything = fit_on + held_out
    dynamics = PlanarDynamics.of(model.pinned(Support.HOOK_1))
    worst = {
        r.name: max(
            window_errors(r, result.after, dynamics, result.inertial_after),
            key=lambda w: w.rms_pos_rad,
            default=None,
        )
        for r in everything
    }
    if args.write is not None:
        # the sensors and the inertial option are not fitted here: kept as the start file (or
        # the shipped one) has them
        kept = load_identified(args.start)
        option = (
            (kept.inertial, kept.inertial_joints, kept.inertial_sources)
            if kept.inertial is not None
            else None
        )
        write_identified(
            args.write,
            result.after,
            _sources(result),
            kept.sensors,
            kept.sensor_sources,
            inertial=option,
        )
    if args.plots is not None:
        _write_plots(args.plots, everything, result, dynamics)
    scene_rms = {r.name: _scene_rms(r, result.after) for r in everything} if args.scene else {}
    if args.json:
        document = result.as_dict()
        if scene_rms:
            document["scene_rms_pos_rad"] = scene_rms
        document["worst_window"] = {
            name: None if w is None else {"start_s": w.start_s, "rms_pos_rad": w.rms_pos_rad}
            for name, w in worst.items()
        }
        print(json.dumps(document, indent=2))
        return EXIT_OK
    _print(result, everything, scene_rms, worst)
    for path in (args.write,):
        if path is not None:
            print(f"wrote {path}")
    return EXIT_OK


def _scene_rms(replay: Replay, joints: JointParameters) -> float:
    simulated = simulate_in_scene(replay, joints)
    return float(trajectory_error(replay, simulated[None])[0][0])


def _sources(result: SysidResult) -> dict[str, str]:
    fitted = ", ".join(result.fitted)
    held = ", ".join(result.held_out) or "none"
    after = {e.name: e.rms_pos_rad for e in result.errors_after}
    rms = ", ".join(f"{name} {value:.3f}" for name, value in after.items())
    text = (
        f"fitted by acromonk sysid (differential evolution, first swings) on {fitted}; "
        f"held out {held}; RMS position error rad: {rms}"
    )
    return dict.fromkeys(FITTED, text)


def _print(
    result: SysidResult,
    replays: list[Replay],
    scene_rms: dict[str, float],
    worst: dict[str, WindowError | None],
) -> None:
    durations = {r.name: (r.time_s.size, r.duration_s) for r in replays}
    before = {e.name: e for e in result.errors_before}
    rows = []
    for e in result.errors_after:
        n, duration = durations[e.name]
        row = [
            e.name,
            "fit" if e.name in result.fitted else "held out",
            f"{n} / {duration:.2f} s",
            f"{before[e.name].rms_pos_rad:.3f}",
            f"{e.rms_pos_rad:.3f}",
            f"{e.rms_vel_rad_s:.3f}",
            "-" if worst[e.name] is None else _window(worst[e.name]),
        ]
        if scene_rms:
            row.append(f"{scene_rms[e.name]:.3f}")
        rows.append(row)
    header = [
        "log",
        "role",
        "samples",
        "RMS pos start rad",
        "RMS pos fit rad",
        "RMS vel fit rad/s",
        f"worst {WINDOW_S:g} s window",
    ]
    print(
        f"{result.evaluations} replays in {result.wall_s:.1f} s (pinned model, hanging from hook_1)"
    )
    print_table(header + (["RMS pos scene rad"] if scene_rms else []), rows)
    print()
    print_table(
        ["parameter", "start", "fitted"],
        [
            [name, f"{getattr(result.before, name):.5g}", f"{getattr(result.after, name):.5g}"]
            for name in FITTED
        ]
        + [
            [name, f"{NO_INERTIAL_CORRECTION[name]:.5g}", f"{value:.5g}"]
            for name, value in (result.inertial_after or {}).items()
        ],
    )


def _window(window: WindowError) -> str:
    return f"{window.rms_pos_rad:.3f} at {window.start_s:.2f} s"


def _write_plots(
    folder: Path, replays: list[Replay], result: SysidResult, dynamics: PlanarDynamics
) -> None:
    """Each replay at the start and at the fit, on the arms the fit replayed on."""
    from acromonk_bt.viz.fidelity import replay_figure
    from acromonk_bt.viz.figures import save_figure

    before = parameter_matrix([result.before])
    fit = parameter_matrix([result.after], result.inertial_after)
    after = {e.name: e.rms_pos_rad for e in result.errors_after}
    for r in replays:
        start, fitted = simulate(r, before, dynamics)[0], simulate(r, fit, dynamics)[0]
        role = "fit" if r.name in result.fitted else "held out"
        title = f"{r.name} ({role}): first swing replayed, RMS pos {after[r.name]:.3f} rad fitted"
        figure = replay_figure(r.time_s, r.x, {"start": start, "fitted": fitted}, title)
        save_figure(figure, folder / f"sysid_{r.name}.png", dpi=90)
