"""Boundary states for another bar spacing: the paper's hook-point inverse kinematics.

The shipped x0 and xf are joint states for the configured spacing. A state that touches a
bar (the release of BF and FB, the end of every swing) is moved with that bar: its swing
hook keeps its offset from the bar and its velocity, and IK gives the joint state.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from acromonk_bt.errors import UsageError
from acromonk_bt.model import PinnedModel, wrap_angle
from acromonk_bt.planning.collocation import bar_positions_yz
from acromonk_bt.planning.config import TrajoptConfig

_BEHIND, _AHEAD = -1.0, 1.0
_RELEASE_MARGIN_M = 3e-3  # the groove's clearance from the release bar, inside x0's
# The hook shell's from that bar, inside x0's (config.release_shell_margin_m): hook_1's
# release at 0.45 m behind leaves the shell 0.46 mm off the bar, moving away at 2.3 mm/s
# (others 13-16 mm/s), and held to that gap no one-pump plan converged (issue 16).
_RELEASE_SHELL_MARGIN_M = 1e-4
# The per-gap BF plans' landing approach (arc_approach_state's elbow offset rad, shoulder
# offset rad, shoulder rate rad/s): the 0.34 m BF's before issue 16's energy work, which
# lowered that plan's arrival (trajectories/BF.yaml) and weighed its elbow work, measured
# on that ladder only. The per-gap plans keep this approach and the authors' cost, but for
# the elbow offset on a far bar (GAP_ARRIVAL_ELBOW_BY_AHEAD).
GAP_ARRIVAL = (0.015, 0.08, -1.0)
# The elbow offset by the gap ahead (m, rad; linear between, constant beyond): the held
# elbow angle at which the hook drops into its groove falls as the arm straightens (the
# scene seats it for -0.02..+0.03 rad at 0.30 m ahead, -0.03..+0.03 at 0.45, -0.04..0.00 at
# 0.58), and +0.015 left the hook on top of the bar at 0.58 m. -0.02 there: flown, it
# seated from -0.0125 to -0.05 rad (on top at -0.005), and the seated (IK) elbow is then
# within the swing hold's hold_tolerance_rad (0.02) of the plan's end, so the hold ends at
# the touch (at -0.03 one flight in 40 held the seated hook at the 3 N m clamp for 0.4 s).
# Every plan for a gap ahead up to 0.45 m stays as it was. The per-gap ZFs (the recovery)
# shift their config's elbow offset by the same rule: at +0.015 their hook, too, stopped on
# top of bar 4. The map and the flights: docs/trees.md, "The landing onto 0.58 m".
GAP_ARRIVAL_ELBOW_BY_AHEAD = ((0.45, GAP_ARRIVAL[0]), (0.58, -0.02))
# A per-gap plan at the authors' pace: their interval bounds and the straight-line start.
AUTHORS_PACE: Mapping[str, object] = MappingProxyType(
    {
        "min_duration_s": None,
        "max_duration_s": None,
        "initial_guess_plan_by_support": None,
        "warm_start_from_plan": False,
    }
)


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


def gap_arrival_elbow_offset_rad(ahead_m: float) -> float:
    """A per-gap BF's elbow offset from the IK pose on the bar ``ahead_m`` ahead, rad."""
    gaps, offsets = zip(*GAP_ARRIVAL_ELBOW_BY_AHEAD, strict=True)
    return float(np.interp(ahead_m, gaps, offsets))


def for_gaps(
    config: TrajoptConfig,
    behind_m: float,
    ahead_m: float,
    pinned: PinnedModel,
    x0: np.ndarray | None = None,
    guess_plan: str | None = None,
) -> TrajoptConfig:
    """One support's forward swing (BF, ZF) for a support bar with these gaps to its bars.

    xf keeps its joint offsets from the IK pose on the bar ahead and its rates (ZF: the arc
    approach of its config, the elbow offset shifted by ``gap_arrival_elbow_offset_rad``'s
    change from the config's spacing to the gap ahead; BF: ``GAP_ARRIVAL``'s with the elbow
    offset for the gap ahead), moved to the new bar; x0 is ``x0`` (for
    BF the release state measured at this gap behind) or the config's own (ZF: rest in Z).
    A release leaves the groove closer to the bar behind's centre than ``bar_clearance_m``
    (the scene: 7.4 mm at 0.45 m; the bar sat in the groove until BR lifted it), so the
    groove's clearance is capped 3 mm inside x0's: after the release the groove may first
    slide closer to the bar's centre (hook_1 at 0.45 m behind, 0.37 m ahead: over 1 mm),
    while the hook shell's clearance, capped 0.1 mm inside x0's, keeps the hook off that bar
    (a release that leaves the shell almost tangent to the bar: hook_1 at 0.45 m behind).
    Without ``guess_plan`` the per-gap plans keep ``AUTHORS_PACE`` (irregular_ladder,
    range_ladder: the 4.4 s plans their campaigns flew). With it (a plan under
    trajectories/, e.g. the shipped 0.34 m ``BF.hook_1.yaml``) the full problem is solved
    from that plan with IPOPT's warm-start options and T free within the config's duration
    bounds: the robot's pace, as the 0.34 m plans.
    Either way the per-gap plans keep the authors' cost (no energy weight) and the
    approach ``GAP_ARRIVAL``: the 0.34 m BF's were tuned for that ladder only.
    """
    where = f"gaps {behind_m:.3f} m behind, {ahead_m:.3f} m ahead"
    if config.behavior[1] != "F":
        raise UsageError(where, f"{config.behavior} ends behind", "plan BF or ZF per gap")
    xf = np.asarray(config.xf, dtype=float)
    x0 = np.asarray(config.x0 if x0 is None else x0, dtype=float)
    clearance_m, shell_margin_m = config.bar_clearance_m, config.release_shell_margin_m
    if config.behavior[0] == "B":
        shell_margin_m = _RELEASE_SHELL_MARGIN_M
        _, shoulder_rad, rate_rad_s = GAP_ARRIVAL
        xf = arc_approach_state(
            pinned,
            np.array([config.ladder_spacing_m, 0.0]),
            gap_arrival_elbow_offset_rad(ahead_m),
            shoulder_rad,
            rate_rad_s,
        )
        groove = pinned.frame_position(pinned.swing_hook, x0[:2])
        released_m = float(np.linalg.norm(groove - np.array([-behind_m, 0.0])))
        clearance_m = min(clearance_m, released_m - _RELEASE_MARGIN_M)
        if clearance_m <= 0.0:
            raise UsageError(
                where,
                f"x0's groove is {released_m * 1e3:.1f} mm from the bar behind's centre",
                "x0 must be a release state: the hook lifted off the bar behind",
            )
    try:
        planned = pinned.inverse_kinematics(np.array([config.ladder_spacing_m, 0.0]))
        moved = pinned.inverse_kinematics(np.array([ahead_m, 0.0])) + xf[:2] - planned
        if config.behavior[0] == "Z":  # BF's xf has the elbow offset for the gap ahead
            moved[1] += gap_arrival_elbow_offset_rad(ahead_m) - gap_arrival_elbow_offset_rad(
                config.ladder_spacing_m
            )
        pace = AUTHORS_PACE
        if guess_plan is not None:
            pace = {
                "initial_guess_plan_by_support": {pinned.support.value: guess_plan},
                "warm_start_from_plan": True,
            }
        return config.replace(
            **pace,
            energy_weight=0.0,
            x0=[float(v) for v in x0],
            bar_clearance_m=clearance_m,
            release_shell_margin_m=shell_margin_m,
            x0_by_support=None,
            xf=[*(float(v) for v in moved), *(float(v) for v in xf[2:])],
            ladder_spacing_m=ahead_m,
            spacing_behind_m=behind_m,
        )
    except ValueError as exc:
        raise UsageError(where, str(exc), "choose gaps the arm can reach") from None
    except UsageError as exc:
        raise UsageError(where, exc.problem, exc.hint) from None
