"""Build a swing controller by name, for the support it serves (what a YAML tree asks for)."""

from __future__ import annotations

from acromonk_bt.control.base import DEFAULT_TORQUE_LIMIT_NM, Controller
from acromonk_bt.control.feedforward import FeedforwardController
from acromonk_bt.control.pd import PDController, PDGains
from acromonk_bt.control.plans import plan_support
from acromonk_bt.control.tvlqr import TVLQRController, TVLQRWeights
from acromonk_bt.errors import UsageError
from acromonk_bt.model import RobotModel, Support

CONTROLLER_KINDS = ("pd", "tvlqr", "feedforward")


def make_controller(
    kind: str,
    robot: RobotModel,
    support: Support,
    use_hook_1_plan_for_both: bool = False,
    torque_limit_nm: float = DEFAULT_TORQUE_LIMIT_NM,
    pd_gains: PDGains | None = None,
    tvlqr_weights: TVLQRWeights | None = None,
    closest_point_window_s: float | None = None,
) -> Controller:
    """A controller for swings hanging from ``support``.

    TVLQR linearizes the model of the support whose plan it tracks: ``support``'s own, or
    hook_1's under the authors' approach (one plan and one gain schedule for both arms).
    """
    if kind == "pd":
        return PDController(pd_gains, torque_limit_nm)
    if kind == "tvlqr":
        model = robot.pinned(plan_support(support, use_hook_1_plan_for_both))
        return TVLQRController(model, tvlqr_weights, closest_point_window_s, torque_limit_nm)
    if kind == "feedforward":
        return FeedforwardController(torque_limit_nm)
    raise UsageError(
        "controller", f"unknown kind {kind!r}", "one of " + ", ".join(CONTROLLER_KINDS)
    )
