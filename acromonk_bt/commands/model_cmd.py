"""``acromonk model info``: the robot's parameters as the URDF gives them; ``acromonk model
hooks``: the hooks' profiles from the authors' meshes, fitted with capsules."""

from __future__ import annotations

import argparse
import itertools
from pathlib import Path

import numpy as np

from acromonk_bt.commands.common import add_model_argument, print_table
from acromonk_bt.errors import UsageError
from acromonk_bt.model import RobotModel, Support


def register(sub: argparse._SubParsersAction, help_text: str) -> None:
    model = sub.add_parser("model", help=help_text)
    model_sub = model.add_subparsers(dest="model_command", metavar="SUBCOMMAND", required=True)
    info = model_sub.add_parser("info", help="print masses, lengths, COMs, inertias, limits")
    add_model_argument(info)
    info.set_defaults(func=run_info)
    hooks = model_sub.add_parser(
        "hooks",
        help="slice the hook meshes in the swing plane and fit capsule chains to them",
        description="Read the authors' hook meshes (hook_1.STL, hook_2_*.STL) from MESH_DIR, "
        "take each hook's profile in the swing plane, fill it with capsules and print the fit "
        "error; --write stores them as the scene's hook file (models/hooks.yaml is this "
        "command's output); --out writes a PNG per hook (profile over the fitted and the "
        "hand-made capsules).",
    )
    hooks.add_argument("mesh_dir", type=Path, metavar="MESH_DIR", help="upstream/models/meshes")
    hooks.add_argument(
        "--surface-radius-mm", type=float, default=0.8, help="outline capsules near the groove"
    )
    hooks.add_argument("--core-radius-mm", type=float, default=5.0, help="wall capsules")
    hooks.add_argument("--write", type=Path, metavar="YAML", help="write the hook file here")
    hooks.add_argument("--out", type=Path, metavar="DIR", help="write hook_<n>_profile.png here")
    hooks.set_defaults(func=run_hooks)


def run_info(args: argparse.Namespace) -> int:
    robot = RobotModel(args.model)
    arm_1, arm_2 = robot.arms()
    print(f"model: {robot.name}  ({robot.urdf_path})")
    print_table(
        ["parameter", arm_1.name, arm_2.name],
        [
            ["mass (kg)", f"{arm_1.mass_kg:.6g}", f"{arm_2.mass_kg:.6g}"],
            ["hook to elbow (m)", f"{arm_1.hook_to_elbow_m:.5f}", f"{arm_2.hook_to_elbow_m:.5f}"],
            [
                "COM from its hook (m)",
                f"{arm_1.com_from_hook_m:.4f}",
                f"{arm_2.com_from_hook_m:.4f}",
            ],
            [
                "COM from elbow (m)",
                f"{arm_1.com_from_elbow_m:.4f}",
                f"{arm_2.com_from_elbow_m:.4f}",
            ],
            [
                "inertia about COM, x axis (kg m^2)",
                f"{arm_1.inertia_about_com_kg_m2:.6g}",
                f"{arm_2.inertia_about_com_kg_m2:.6g}",
            ],
        ],
    )
    damping = robot.urdf_damping_nms_rad
    print_table(
        ["joint", "effort limit (N m)", "velocity limit (rad/s)", "damping (N m s/rad)"],
        [
            ["shoulder (hook on bar, passive)", "0", "-", f"{damping[0]:.3g}"],
            [
                "elbow (qdd100)",
                f"{robot.elbow_effort_limit_nm:.3g}",
                f"{robot.elbow_velocity_limit_rad_s:.3g}",
                f"{damping[1]:.3g}",
            ],
        ],
    )
    print(
        f"total mass {robot.total_mass_kg:.6g} kg; hook-to-hook reach {robot.reach_m:.4f} m; "
        f"hanging equilibrium q1 = {_hanging_q1(robot):+.4f} rad"
    )
    return 0


def _hanging_q1(robot: RobotModel) -> float:
    """q1 where gravity balances with the elbow straight (q2 = 0): the offsets make it != 0."""
    pinned = robot.pinned()
    q1 = 0.0
    for _ in range(20):
        g = pinned.gravity(np.array([q1, 0.0]))[0]
        stiffness = pinned.gravity(np.array([q1 + 1e-6, 0.0]))[0] - g
        q1 -= g * 1e-6 / stiffness
    return q1


def run_hooks(args: argparse.Namespace) -> int:
    try:
        from acromonk_bt.sim import hook_profile as hp
    except ImportError as exc:
        raise UsageError(
            "acromonk model hooks", f"needs {exc.name}", "pip install numpy-stl shapely"
        ) from None
    if not (0.0 < args.surface_radius_mm <= args.core_radius_mm):
        raise UsageError("--surface-radius-mm", "must be > 0 and at most --core-radius-mm")
    if args.out is not None and not args.out.is_dir():
        raise UsageError(f"--out {args.out}", "the folder does not exist", "create it first")
    if args.write is not None and not args.write.parent.is_dir():
        raise UsageError(f"--write {args.write}", "the folder does not exist", "create it first")
    bar_m = hp.bar_radius_m(args.mesh_dir)
    fitted = {
        hook: hp.fit_hook(
            args.mesh_dir, hook, args.surface_radius_mm * 1e-3, args.core_radius_mm * 1e-3
        )
        for hook in (Support.HOOK_1, Support.HOOK_2)
    }
    rows = [
        [
            hook.value,
            str(len(f.capsules)),
            str(sum(f.groove)),
            f"{f.fit_error_outline_m * 1e3:.2f}",
            f"{f.fit_error_groove_tip_m * 1e3:.2f}",
            f"{f.groove_radius_m * 1e3:.2f}",
        ]
        for hook, f in fitted.items()
    ]
    if args.out is not None:
        for hook, f in fitted.items():
            _write_hook_png(args.out / f"{hook.value}_profile.png", hook, f, bar_m)
    if args.write is not None:
        command = f"acromonk model hooks MESH_DIR --surface-radius-mm {args.surface_radius_mm:g} "
        command += f"--core-radius-mm {args.core_radius_mm:g} --write {args.write.name}"
        hp.write_hook_file(args.write, args.mesh_dir, fitted, command)
    print(f"bar radius (stick mesh) {bar_m * 1e3:.2f} mm")
    print_table(
        [
            "hook",
            "capsules",
            "of them groove",
            "fit error, whole outline mm",
            f"fit error, groove and tip (< {hp.GROOVE_TIP_RADIUS_M * 1e3:.0f} mm) mm",
            "groove radius mm",
        ],
        rows,
    )
    if args.write is not None:
        print(f"wrote {args.write}")
    return 0


def _write_hook_png(path: Path, hook: Support, fitted, bar_m: float) -> None:
    from acromonk_bt.hooks import ARM_ATTACH_D_M, HookGeometry
    from acromonk_bt.viz.fidelity import hook_profile_figure
    from acromonk_bt.viz.figures import save_figure

    geometry = HookGeometry()
    elbow_yz = RobotModel().pinned(Support.HOOK_1).joint_position(2, np.zeros(2))
    elbow_f = float(elbow_yz[0])  # hook_1 hanging straight: f is world y
    line = geometry.centreline_df(bar_m, np.array([ARM_ATTACH_D_M, elbow_f]))
    hand_made = [(np.array([a, b]), geometry.capsule_radius_m) for a, b in itertools.pairwise(line)]
    capsules = [(np.array([c.a, c.b]), c.radius_m) for c in fitted.capsules]
    title = (
        f"{hook.value}: mesh profile in the swing plane (canonical hook frame) over the "
        f"mesh scene's {len(capsules)} fitted capsules and the default scene's "
        f"{len(hand_made)} hand-made ones"
    )
    outline = np.asarray(fitted.profile.exterior.coords)
    figure = hook_profile_figure(outline, capsules, hand_made, bar_m, title, fitted.shell)
    save_figure(figure, path, dpi=90)
