"""Where each bar must press on its hook when the robot hangs from both (B or F) and the
elbow holds a torque: the closed chain's statics.

With both grooves on bars the robot is a rigid triangle (bar, elbow, bar): an elbow torque
cannot move it, only load the hooks. Each arm's moment balance about the elbow and the
whole robot's force balance fix the two bar forces exactly (4 equations, 4 unknowns), with
no contact model involved. A hook can carry its force only if the bar can press on its
surface in that direction: within the groove's wrap (the mesh hook's lips, +-61 degrees of
its "up"), or beyond it by at most the friction angle. So the direction says which hook a
release lifts first, whatever the contact's softness (docs/fidelity.md, Test 4).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from acromonk_bt.model import ELBOW_JOINT, Support
from acromonk_bt.sim.scene import HOOKS, Scene


@dataclass(frozen=True)
class HookLoad:
    """The bar's force on one hook: world (y, z) in N, and its direction measured from the
    hook's "up" (its canonical -d axis, the groove's apex), in degrees, positive towards
    the hook's +f side (the tip), negative towards its -f side (the C behind the groove)."""

    force_n: np.ndarray
    angle_deg: float


def _cross(a: np.ndarray, b: np.ndarray) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


def closed_chain_loads(
    scene: Scene, data: mujoco.MjData, elbow_torque_nm: float
) -> dict[Support, HookLoad]:
    """The bar forces on both hooks of ``scene``'s robot posed as ``data`` (forwarded), both
    grooves on bars, the elbow's joint torque ``elbow_torque_nm`` (on link_2 relative to
    hook_1's arm, the motor's convention, after any torque scale), gravity only (at rest)."""
    m = scene.model
    elbow = m.joint(ELBOW_JOINT).id
    link_2 = int(m.jnt_bodyid[elbow])
    elbow_yz = data.xanchor[elbow][1:].copy()
    weight, moment_about_elbow = {}, {}
    for arm in HOOKS:
        bodies = [b for b in range(1, m.nbody) if _on_arm(m, b, link_2) == (arm is Support.HOOK_2)]
        bodies = [b for b in bodies if _robot_body(m, b, scene)]
        mass = float(sum(m.body_mass[b] for b in bodies))
        com = sum(m.body_mass[b] * data.xipos[b][1:] for b in bodies) / mass
        gravity = np.asarray(m.opt.gravity[1:], dtype=float) * mass
        weight[arm] = gravity
        moment_about_elbow[arm] = _cross(com - elbow_yz, gravity)
    g1, g2 = (scene.groove_yz(data, hook) for hook in HOOKS)
    # unknowns F1 (y, z), F2 (y, z): each arm's moments about the elbow, then the forces
    a1, a2 = g1 - elbow_yz, g2 - elbow_yz
    matrix = np.array(
        [[-a1[1], a1[0], 0, 0], [0, 0, -a2[1], a2[0]], [1, 0, 1, 0], [0, 1, 0, 1]], dtype=float
    )
    total = weight[Support.HOOK_1] + weight[Support.HOOK_2]
    rhs = np.array(
        [
            elbow_torque_nm - moment_about_elbow[Support.HOOK_1],
            -elbow_torque_nm - moment_about_elbow[Support.HOOK_2],
            -total[0],
            -total[1],
        ]
    )
    forces = np.linalg.solve(matrix, rhs)
    loads = {}
    for hook, force in zip(HOOKS, (forces[:2], forces[2:]), strict=True):
        down, tip_side = scene.canonical_axes(data, hook).T
        angle = math.degrees(math.atan2(float(force @ tip_side), float(-force @ down)))
        loads[hook] = HookLoad(force, angle)
    return loads


def _on_arm(m: mujoco.MjModel, body: int, root: int) -> bool:
    """Whether ``body`` is ``root`` or below it."""
    while body > 0:
        if body == root:
            return True
        body = int(m.body_parentid[body])
    return False


def _robot_body(m: mujoco.MjModel, body: int, scene: Scene) -> bool:
    """Bodies of the robot (below hook_1's planar root), not the world's loose obstacles."""
    return _on_arm(m, body, scene.hook_body[Support.HOOK_1])
