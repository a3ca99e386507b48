"""``acromonk model info``: the robot's parameters as the URDF gives them."""

from __future__ import annotations

import argparse

import numpy as np

from acromonk_bt.commands.common import add_model_argument, print_table
from acromonk_bt.model import RobotModel


def register(sub: argparse._SubParsersAction, help_text: str) -> None:
    model = sub.add_parser("model", help=help_text)
    model_sub = model.add_subparsers(dest="model_command", metavar="SUBCOMMAND", required=True)
    info = model_sub.add_parser("info", help="print masses, lengths, COMs, inertias, limits")
    add_model_argument(info)
    info.set_defaults(func=run_info)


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
