"""Build a swing controller by name, for the support it serves (what a YAML tree asks for)."""

from __future__ import annotations

import functools
import logging
from dataclasses import replace
from pathlib import Path

from acromonk_bt.control.base import DEFAULT_TORQUE_LIMIT_NM, Controller
from acromonk_bt.control.feedforward import FeedforwardController
from acromonk_bt.control.pd import (
    KD_MARGIN,
    PDController,
    PDGains,
    floating_elbow_mobility,
    kd_limit_nms_rad,
)
from acromonk_bt.control.plans import plan_support
from acromonk_bt.control.rl_policy import make_rl_policy
from acromonk_bt.control.rollout import DEFAULT_CONTROL_RATE_HZ
from acromonk_bt.control.tvlqr import TVLQRController, TVLQRWeights
from acromonk_bt.errors import UsageError
from acromonk_bt.model import RobotModel, Support

log = logging.getLogger(__name__)

CONTROLLER_KINDS = ("pd", "tvlqr", "feedforward", "rl")


def pd_gains_for(
    robot: RobotModel,
    support: Support,
    control_rate_hz: float = DEFAULT_CONTROL_RATE_HZ,
    actuation_delay_s: float = 0.0,
) -> PDGains:
    """The paper's gains, with Kd lowered where the elbow needs it to stay stable, and Kp
    where the torque takes effect late (``DELAYED_KP_NM_RAD``).

    The bound is Kd T b <= 2 * KD_MARGIN for the elbow's mobility b. Pinned, hanging from
    hook_2 (the motor arm swings, its mass at the elbow) b peaks at 473 /(kg m^2), hook_1
    171; but the hook is a contact, not a pin: with the hook free to slide b = 800 on either
    support (floating_elbow_mobility), which bounds Kd to 0.56 at 300 Hz. Measured in the
    scene, hanging from hook_1 over the BF plan (RMS torque error): Kd 2.0 -> 2.05 N m
    (chatter at the 3 N m limit), 1.5 -> 1.27, 1.0 -> 0.40, 0.75 -> 0.30, 0.5 -> 0.29.
    """
    gains = PDGains()
    if actuation_delay_s > 0.0 and gains.kp_nm_rad > DELAYED_KP_NM_RAD:
        gains = replace(gains, kp_nm_rad=DELAYED_KP_NM_RAD)
    period_s = 1.0 / control_rate_hz
    floating = 2.0 * KD_MARGIN / (period_s * _floating_mobility(robot.urdf_path))
    limit = min(kd_limit_nms_rad(robot.pinned(support), period_s), floating)
    if gains.kd_nms_rad <= limit:
        return gains
    log.info(
        "PD on %s at %.0f Hz: Kd %.2f -> %.2f N m s/rad (sampled-data stability bound)",
        Support(support).value,
        control_rate_hz,
        gains.kd_nms_rad,
        limit,
    )
    return replace(gains, kd_nms_rad=limit)


# Kp for a delayed torque (the hardware loop: one control period). The PD then acts on the
# state predicted with the pinned model (control/delay.py), exact for a pinned hook; a hook
# that slides in its groove has up to 4.7x the pinned elbow mobility from hook_1 (800 vs
# 171 /(kg m^2)), and the prediction's error grows with Kp. Measured in the scene,
# forward_5x with one period of latency, seeds 0-9: Kp 100 chatters at the 3 N m limit in
# the hook_1 swings (energy up to 22.0 J against 15.7 J undelayed, RMS torque error up to
# 0.46 N m); Kp 50: 15.8 J, 0.14 N m, RMS elbow error 1.8 mrad (undelayed Kp 100: 1.2).
DELAYED_KP_NM_RAD = 50.0


@functools.lru_cache(maxsize=4)
def _floating_mobility(urdf_path: Path) -> float:
    return floating_elbow_mobility(urdf_path)


# TVLQR weights for the contact scene. The paper's (TVLQRWeights(): q1 weighted 0.01) leave the
# shoulder to the passive swing; in the scene a sigma_BR0 start then ends the BF plan up to
# ~0.1 rad off in q1, and a late arrival falls onto the bar fast enough to knock the old
# support hook off. Weighting q1 and dq1 100x and 10x (end: 100x, 10x) halves that spread.
# Measured over 100 sigma_BR0 trials (tests/test_control_contact.py's procedure): hook_1
# 94 -> 98 landings, hook_2 100 -> 99.
SCENE_TVLQR_WEIGHTS = TVLQRWeights(
    q_diag=(1.0, 5.0, 0.1, 0.1), qf_diag=(4.0, 20.0, 0.4, 0.4), r=5.0
)


def make_controller(
    kind: str,
    robot: RobotModel,
    support: Support,
    use_hook_1_plan_for_both: bool = False,
    torque_limit_nm: float = DEFAULT_TORQUE_LIMIT_NM,
    pd_gains: PDGains | None = None,
    tvlqr_weights: TVLQRWeights | None = None,
    closest_point_window_s: float | None = None,
    control_rate_hz: float = DEFAULT_CONTROL_RATE_HZ,
    actuation_delay_s: float = 0.0,
) -> Controller:
    """A controller for swings hanging from ``support``, ticked at ``control_rate_hz``.

    PD uses ``pd_gains`` as given, else ``pd_gains_for`` the support. TVLQR uses
    ``tvlqr_weights`` as given, else ``SCENE_TVLQR_WEIGHTS``, and linearizes the
    model of the support whose plan it tracks: ``support``'s own, or hook_1's under the
    authors' approach (one plan and one gain schedule for both arms). With an
    ``actuation_delay_s`` both act on the state predicted, with the model of the support
    that holds, for when their torque takes effect (``Controller.compensate_delay``).
    """
    if kind == "pd":
        gains = (
            pd_gains
            if pd_gains is not None
            else pd_gains_for(robot, support, control_rate_hz, actuation_delay_s)
        )
        return _delayed(
            PDController(gains, torque_limit_nm), robot, support, control_rate_hz, actuation_delay_s
        )
    if kind == "tvlqr":
        model = robot.pinned(plan_support(support, use_hook_1_plan_for_both))
        weights = tvlqr_weights if tvlqr_weights is not None else SCENE_TVLQR_WEIGHTS
        tvlqr = TVLQRController(model, weights, closest_point_window_s, torque_limit_nm)
        return _delayed(tvlqr, robot, support, control_rate_hz, actuation_delay_s)
    if kind == "feedforward":
        return FeedforwardController(torque_limit_nm)
    if kind == "rl":
        return make_rl_policy(support, torque_limit_nm)
    raise UsageError(
        "controller", f"unknown kind {kind!r}", "one of " + ", ".join(CONTROLLER_KINDS)
    )


def _delayed(
    controller: Controller,
    robot: RobotModel,
    support: Support,
    control_rate_hz: float,
    actuation_delay_s: float,
) -> Controller:
    if actuation_delay_s > 0.0:
        controller.compensate_delay(robot.pinned(support), actuation_delay_s, 1.0 / control_rate_hz)
    return controller
