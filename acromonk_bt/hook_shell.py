"""The swing hook's shell (points inside the scene's hook capsules) in the pinned frame.

Shared by the planner (keeps the shell off the bars) and the swing node (ends a swing when
the shell touches the target bar, from the estimated state): one description of the hook,
the same one the MuJoCo scene collides (the hand-made ``hooks.HookGeometry`` by default,
``hooks.MeshHooks`` in ``SceneConfig.mesh_scene``). Every point of the hook's surface is
within ``hooks.SHELL_RADIUS_M`` of a shell point.
"""

from __future__ import annotations

import math

import numpy as np

from acromonk_bt.hooks import SHELL_RADIUS_M, HookGeometry, MeshHooks
from acromonk_bt.model import PinnedModel, RobotModel, Support


def shell_rest_yz(
    robot: RobotModel, bar_radius_m: float, hook: MeshHooks | HookGeometry | None = None
) -> np.ndarray:
    """The swing hook's shell points (m, 2) relative to its groove at q = 0, world (y, z).

    At q = 0 the swing arm points up from its hook, so the canonical d is +z and f (d a
    quarter turn anticlockwise) is -y; at q the hook has turned by q1 + q2. ``hook``: the
    scene's (the hand-made chain by default); the mesh hooks are one shape to 0.1 mm, so
    hook_2's shell stands for either swing hook. The arm line's offset along f is the
    elbow's y at q = 0 (both hooks are built with it, sim/scene.py).
    """
    shape = hook if hook is not None else HookGeometry()
    elbow_f_m = float(robot.pinned(Support.HOOK_1).joint_position(2, np.zeros(2))[0])
    df = shape.shell_df(Support.HOOK_2.value, bar_radius_m, elbow_f_m)
    return np.column_stack([-df[:, 1], df[:, 0]])


def shell_points_yz(pinned: PinnedModel, q: np.ndarray, rest_yz: np.ndarray) -> np.ndarray:
    """World (y, z) of the shell points (m, 2) at joint angles ``q``."""
    groove = pinned.frame_position(pinned.swing_hook, q)
    c, s = math.cos(q[0] + q[1]), math.sin(q[0] + q[1])
    return groove + rest_yz @ np.array([[c, s], [-s, c]])


def shell_gap_m(
    pinned: PinnedModel,
    q: np.ndarray,
    rest_yz: np.ndarray,
    bar_yz: np.ndarray,
    bar_radius_m: float,
) -> float:
    """Gap between the shell and the surface of the bar at ``bar_yz`` (< 0: overlapping)."""
    points = shell_points_yz(pinned, np.asarray(q, dtype=float)[:2], rest_yz)
    distance = float(np.min(np.linalg.norm(points - np.asarray(bar_yz), axis=1)))
    return distance - bar_radius_m - SHELL_RADIUS_M
