"""Symbolic (CasADi) dynamics and swing-hook kinematics of the pinned robot, through adam.

hook_1 support feeds adam the URDF as written; hook_2 support feeds it a URDF string
written from the re-rooted Pinocchio model, so both come from the one file and no
parameter is copied by hand.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as cs
import numpy as np
import pinocchio as pin
from adam.casadi import KinDynComputations

from acromonk_bt.model import ELBOW_JOINT, SHOULDER_JOINT, PinnedModel, RobotModel, Support

_JOINTS = [SHOULDER_JOINT, ELBOW_JOINT]
_FLOAT = "{:.17g}"


def _vec(values: np.ndarray) -> str:
    return " ".join(_FLOAT.format(float(v)) for v in values)


def _origin(placement: pin.SE3) -> str:
    rpy = pin.rpy.matrixToRpy(placement.rotation)
    return f'<origin xyz="{_vec(placement.translation)}" rpy="{_vec(rpy)}"/>'


def _inertial(inertia: pin.Inertia) -> str:
    i = inertia.inertia
    return (
        f'<inertial><origin xyz="{_vec(inertia.lever)}" rpy="0 0 0"/>'
        f'<mass value="{_FLOAT.format(inertia.mass)}"/>'
        f'<inertia ixx="{i[0, 0]:.17g}" ixy="{i[0, 1]:.17g}" ixz="{i[0, 2]:.17g}" '
        f'iyy="{i[1, 1]:.17g}" iyz="{i[1, 2]:.17g}" izz="{i[2, 2]:.17g}"/></inertial>'
    )


def urdf_from_pinned(model: pin.Model) -> str:
    """A URDF string of a two-revolute-joint Pinocchio chain, its operational frames as links.

    Each joint's body becomes a link carrying that joint's (lumped) inertia; every
    operational or body frame (a URDF's links) becomes a massless link on a fixed joint, so
    adam can do kinematics on it.
    """
    if model.njoints != 3:
        raise ValueError(f"expected a two-joint chain, got {model.njoints - 1} joints")
    body = {1: "support_arm", 2: "swing_arm"}
    parts = [f'<robot name="{model.name}">', '<link name="bar"/>']
    for joint_id, parent in ((1, "bar"), (2, body[1])):
        if model.joints[joint_id].shortname() != "JointModelRX":
            raise ValueError(f"joint {model.names[joint_id]} is not a revolute joint about x")
        parts.append(
            f'<joint name="{model.names[joint_id]}" type="revolute">'
            f"{_origin(model.jointPlacements[joint_id])}"
            f'<parent link="{parent}"/><child link="{body[joint_id]}"/>'
            '<axis xyz="1 0 0"/>'
            f'<limit lower="{model.lowerPositionLimit[joint_id - 1]:.17g}" '
            f'upper="{model.upperPositionLimit[joint_id - 1]:.17g}" '
            f'effort="{model.effortLimit[joint_id - 1]:.17g}" '
            f'velocity="{model.velocityLimit[joint_id - 1]:.17g}"/></joint>'
        )
        parts.append(f'<link name="{body[joint_id]}">{_inertial(model.inertias[joint_id])}</link>')
    for frame in model.frames:
        if frame.type not in (pin.FrameType.OP_FRAME, pin.FrameType.BODY) or not frame.parentJoint:
            continue
        parts.append(
            f'<joint name="{frame.name}_mount" type="fixed">{_origin(frame.placement)}'
            f'<parent link="{body[frame.parentJoint]}"/><child link="{frame.name}"/></joint>'
            f'<link name="{frame.name}"/>'
        )
    parts.append("</robot>")
    return "\n".join(parts)


@dataclass(frozen=True)
class SymbolicDynamics:
    """CasADi functions of the robot hanging from ``support``.

    ``f(x, u) -> dx/dt`` (4,), ``swing_hook_yz(q) -> (y, z)`` of the swing hook's groove.
    """

    support: Support
    f: cs.Function
    swing_hook_yz: cs.Function
    urdf: str


def symbolic_dynamics(robot: RobotModel, support: Support) -> SymbolicDynamics:
    """Build f(x, u) and the swing hook's forward kinematics for ``support`` from the URDF
    (from the Pinocchio model when it is re-rooted or carries identified inertials)."""
    support = Support(support)
    pinned: PinnedModel = robot.pinned(support)
    if support is Support.HOOK_1 and robot.inertial is None:
        urdf = robot.urdf_path.read_text()
    else:
        urdf = urdf_from_pinned(pinned.model)
    gravity = np.concatenate([pinned.model.gravity.linear, np.zeros(3)])
    kindyn = KinDynComputations(urdf, _JOINTS, gravity=gravity)
    x = cs.SX.sym("x", 4)
    u = cs.SX.sym("u")
    q, dq = x[:2], x[2:]
    base = cs.SX.eye(4)
    # the elbow's armature (RobotModel(joints=...)): a rotor's inertia on the elbow's diagonal
    mass = kindyn.mass_matrix(base, q)[6:, 6:] + cs.diag(cs.DM(pinned.model.armature))
    bias = kindyn.bias_force(base, q, cs.SX.zeros(6), dq)[6:]
    damping = cs.DM(pinned.damping_nms_rad)
    tau = cs.vertcat(0.0, pinned.torque_scale * u) - damping * dq - bias
    det = mass[0, 0] * mass[1, 1] - mass[0, 1] * mass[1, 0]
    ddq = (
        cs.vertcat(
            mass[1, 1] * tau[0] - mass[0, 1] * tau[1], mass[0, 0] * tau[1] - mass[1, 0] * tau[0]
        )
        / det
    )
    f = cs.Function("f", [x, u], [cs.vertcat(dq, ddq)], ["x", "u"], ["xdot"])
    q_sym = cs.SX.sym("q", 2)
    world_T_hook = kindyn.forward_kinematics(pinned.swing_hook, base, q_sym)
    hook_yz = cs.Function("swing_hook_yz", [q_sym], [world_T_hook[1:3, 3]], ["q"], ["yz"])
    return SymbolicDynamics(support, f, hook_yz, urdf)
