"""Boundary states for another bar spacing: the paper's hook-point inverse kinematics.

The shipped x0 and xf are joint states for the configured spacing. A state that touches a
bar (the release of BF and FB, the end of every swing) is moved with that bar: its swing
hook keeps its offset from the bar and its velocity, and IK gives the joint state.
"""

from __future__ import annotations

import numpy as np

from acromonk_bt.errors import UsageError
from acromonk_bt.model import PinnedModel, wrap_angle
from acromonk_bt.planning.collocation import bar_positions_yz
from acromonk_bt.planning.config import TrajoptConfig

_BEHIND, _AHEAD = -1.0, 1.0


def _bar_sides(behavior: str) -> dict[str, float]:
    """Which boundary state relates to which bar: -1 behind, +1 ahead (Z hangs free)."""
    start, end = behavior[0], behavior[1]
    sides = {"xf": _BEHIND if end == "B" else _AHEAD}
    if start != "Z":
        sides["x0"] = _BEHIND if start == "B" else _AHEAD
    return sides


def move_with_bar(x: np.ndarray, shift_y_m: float, pinned: PinnedModel) -> np.ndarray:
    """State whose swing hook is ``shift_y_m`` further along y, with the same hook velocity."""
    x = np.asarray(x, dtype=float)
    hook = pinned.frame_position(pinned.swing_hook, x[:2])
    velocity = pinned.frame_velocity(pinned.swing_hook, x[:2], x[2:])
    target = hook + np.array([shift_y_m, 0.0])
    branches = [pinned.inverse_kinematics(target, elbow_up=up) for up in (True, False)]
    q = min(branches, key=lambda b: np.linalg.norm([wrap_angle(v) for v in b - x[:2]]))
    return np.concatenate([q, pinned.inverse_kinematics_velocity(q, velocity)])


def for_ladder_spacing(
    config: TrajoptConfig, spacing_m: float, pinned: PinnedModel
) -> TrajoptConfig:
    """``config`` for bars ``spacing_m`` apart, hanging as ``pinned``; errors name the option."""
    where = f"--ladder-spacing {spacing_m}"
    shift = spacing_m - config.ladder_spacing_m
    changes: dict[str, object] = {"ladder_spacing_m": spacing_m}
    try:
        bar_positions_yz(config.replace(ladder_spacing_m=spacing_m), pinned.reach_m)
        for key, side in _bar_sides(config.behavior).items():
            moved = move_with_bar(np.asarray(getattr(config, key)), side * shift, pinned)
            changes[key] = [float(v) for v in moved]
        return config.replace(**changes)
    except ValueError as exc:
        raise UsageError(where, str(exc), "choose a spacing the arm can reach") from None
    except UsageError as exc:
        raise UsageError(where, exc.problem, exc.hint) from None


def arc_approach_state(
    pinned: PinnedModel,
    bar_yz: np.ndarray,
    elbow_offset_rad: float,
    shoulder_offset_rad: float,
    shoulder_rate_rad_s: float,
) -> np.ndarray:
    """A swing's end state on the support arm's arc through a bar (trajectories/BF.yaml).

    q is the IK solution with the swing hook's groove on the bar centre, plus the offsets;
    the elbow is still and the shoulder turns at ``shoulder_rate_rad_s``, so holding q2
    from there brings the hook onto the bar along the arc, early or late.
    """
    q = pinned.inverse_kinematics(np.asarray(bar_yz, dtype=float))
    offsets = np.array([shoulder_offset_rad, elbow_offset_rad])
    return np.concatenate([q + offsets, [shoulder_rate_rad_s, 0.0]])
