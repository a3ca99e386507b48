"""The robot as planar polylines, vectorised over ticks: arms from the planar 2-link
kinematics, hooks as the sim's hook centreline turned with their arms."""

from __future__ import annotations

import math

import numpy as np

from acromonk_bt.hooks import HookGeometry
from acromonk_bt.model import RobotModel, Support

_ARM_ATTACH_D_M = 0.06  # where the hook's leg meets the arm's line, as in sim/scene.py


def _rotate(vectors: np.ndarray, angle_rad: np.ndarray) -> np.ndarray:
    """Rotate (n, 2) planar (y, z) vectors by (n,) angles, anticlockwise seen from +x."""
    c, s = np.cos(angle_rad), np.sin(angle_rad)
    y, z = vectors[..., 0], vectors[..., 1]
    return np.stack([c * y - s * z, s * y + c * z], axis=-1)


class RobotDrawing:
    """World points of both arms and hooks for pinned states hanging from a support groove.

    Rigid planar links: elbow = R(q1) e0 and swing groove = R(q1) e0 + R(q1 + q2) a0, with
    e0 and a0 the elbow and the swing arm at q = 0 of each support's pinned model.
    """

    def __init__(self, model: RobotModel, bar_radius_m: float) -> None:
        self._e0: dict[Support, np.ndarray] = {}
        self._a0: dict[Support, np.ndarray] = {}
        for support in (Support.HOOK_1, Support.HOOK_2):
            pinned = model.pinned(support)
            q0 = np.zeros(2)
            self._e0[support] = pinned.joint_position(2, q0)
            self._a0[support] = pinned.frame_position(support.other.value, q0) - self._e0[support]
        # Each hook's outline lives in its canonical frame (d along the arm away from the hook,
        # f = d turned +90 deg; hooks.py). At q = 0 hanging from hook_1, d points down for
        # hook_1 and up for hook_2; beta is the arm's (groove -> elbow) angle in that frame.
        e0, a0 = self._e0[Support.HOOK_1], self._a0[Support.HOOK_1]
        self._beta = {
            Support.HOOK_1: math.atan2(e0[1], e0[0]) + math.pi / 2.0,
            Support.HOOK_2: math.atan2(-a0[1], -a0[0]) - math.pi / 2.0,
        }
        arm_m = {
            Support.HOOK_1: float(np.linalg.norm(e0)),
            Support.HOOK_2: float(np.linalg.norm(a0)),
        }
        geometry = HookGeometry()
        self._outline_df = {
            hook: geometry.centreline_df(
                bar_radius_m, [_ARM_ATTACH_D_M, arm_m[hook] * math.sin(beta)]
            )
            for hook, beta in self._beta.items()
        }

    def joints(
        self, support: np.ndarray, x: np.ndarray, origin_yz: np.ndarray
    ) -> dict[str, np.ndarray]:
        """World (n, 2) positions of ``hook_1``, ``elbow`` and ``hook_2`` (grooves), m.

        Args:
            support: (n,) 1 (hook_1) or 2 (hook_2), the support of each row's state.
            x: (n, 4) pinned states of those supports.
            origin_yz: (n, 2) world position of each row's support groove, m.
        """
        n = len(support)
        elbow, swing = np.empty((n, 2)), np.empty((n, 2))
        for code, hook in ((1, Support.HOOK_1), (2, Support.HOOK_2)):
            rows = support == code
            q1, q2 = x[rows, 0], x[rows, 1]
            elbow[rows] = _rotate(np.broadcast_to(self._e0[hook], (rows.sum(), 2)), q1)
            swing[rows] = elbow[rows] + _rotate(
                np.broadcast_to(self._a0[hook], (rows.sum(), 2)), q1 + q2
            )
        elbow += origin_yz
        swing += origin_yz
        first = (support == 1)[:, None]
        return {
            "hook_1": np.where(first, origin_yz, swing),
            "elbow": elbow,
            "hook_2": np.where(first, swing, origin_yz),
        }

    def outline_df(self, hook: Support) -> np.ndarray:
        """The hook's outline (m, 2) in its canonical frame (d, f), m."""
        return self._outline_df[hook]

    def hook_angle(self, hook: Support, groove_yz: np.ndarray, elbow_yz: np.ndarray) -> np.ndarray:
        """World angle (n,) of ``hook``'s canonical d axis (anticlockwise from +y), rad: the
        outline in the world is ``groove + R(angle) @ outline_df``."""
        arm = elbow_yz - groove_yz
        return np.arctan2(arm[:, 1], arm[:, 0]) - self._beta[hook]
