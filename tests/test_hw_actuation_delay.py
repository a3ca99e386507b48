"""PD and TVLQR when their torque takes effect one control period after the reading.

The hardware backend sends each torque with the next tick's frame, so the loop runs with
one period of delay; the controllers then act on the state predicted for when their torque
lands (``Controller.compensate_delay``).
"""

from __future__ import annotations

import os

import numpy as np
import pytest
from control_support import X_BR0, feasible_plan

from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.control.pd import PDController, PDGains
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import DELAYED_KP_NM_RAD, make_controller, pd_gains_for
from acromonk_bt.control.rollout import rk4_step
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.hw.config import parse_hw_config
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.resources import resource_path
from acromonk_bt.runner import Runner

PERIOD_S = 1.0 / 300.0


def delayed_rollout(
    controller: PDController, model, plan, x0: np.ndarray, delay_ticks: int = 1
) -> tuple[np.ndarray, np.ndarray]:
    """The pinned model under ``controller``, each torque applied ``delay_ticks`` periods
    after the state it was computed from (the hardware loop's zero-order hold)."""
    controller.reset(plan)
    n = round(plan.duration_s / PERIOD_S)
    in_flight = [0.0] * delay_ticks
    x = np.asarray(x0, dtype=float)
    xs, us = [x], []
    for i in range(n):
        in_flight.append(controller.torque(i * PERIOD_S, x))
        u = in_flight.pop(0)
        for _ in range(4):
            x = rk4_step(model, x, u, PERIOD_S / 4)
        xs.append(x)
        us.append(u)
    return np.array(xs[:-1]), np.array(us)


@pytest.fixture(scope="module")
def robot():
    return RobotModel()


@pytest.mark.parametrize("support", list(Support), ids=lambda s: s.value)
def test_one_period_of_delay_breaks_the_paper_pd_and_the_prediction_restores_it(robot, support):
    """The paper's Kp on a one-period-late elbow: no Kd is stable (the delay's extra pole);
    predicting the state at the torque's time makes the loop the undelayed one again."""
    model = robot.pinned(support)
    plan = feasible_plan(model, X_BR0, duration_s=1.0)
    gains = pd_gains_for(robot, support)  # the undelayed loop's gains
    x0 = plan.x0 + np.array([0.0, 0.05, 0.0, 0.0])
    ref = np.array([plan.state(i * PERIOD_S) for i in range(round(plan.duration_s / PERIOD_S))])
    blind = PDController(gains, torque_limit_nm=3.0)
    xs, us = delayed_rollout(blind, model, plan, x0)
    # a limit cycle at the torque limit to the plan's end instead of tracking: tens of mrad
    # off (the plan's own torque is 0.3 N m)
    assert np.abs(us[-100:]).max() == 3.0 and np.abs(xs[-100:, 1] - ref[-100:, 1]).max() > 0.02
    predicting = PDController(gains, torque_limit_nm=3.0)
    predicting.compensate_delay(model, PERIOD_S, PERIOD_S)
    xs, us = delayed_rollout(predicting, model, plan, x0)
    # a 0.05 rad start error closed within 0.2 s, then on the plan to a few mrad (Kp = 100)
    late = slice(round(0.2 / PERIOD_S), None)
    assert np.abs(xs[late, 1] - ref[late, 1]).max() < 0.005
    # after the first correction (0.05 rad x Kp saturates) the plan's 0.3 N m, no chatter
    assert np.abs(us[late]).max() < 1.0


def test_the_prediction_integrates_the_torques_already_sent_in_order(robot):
    """A delay of 1.5 periods: the older torque acts for the half period left, then the
    newer for a whole one; the reference is read at the time the new torque lands."""
    model = robot.pinned(Support.HOOK_1)
    plan = feasible_plan(model, X_BR0, duration_s=1.0)
    controller = PDController(PDGains(kp_nm_rad=10.0, kd_nms_rad=0.1), torque_limit_nm=3.0)
    controller.compensate_delay(model, 1.5 * PERIOD_S, PERIOD_S)
    controller.reset(plan)
    x = plan.x0
    u_old = controller.torque(0.0, x)
    u_new = controller.torque(PERIOD_S, x)
    predicted = controller.delay.predicted(x)
    expected = rk4_step(model, rk4_step(model, x, u_old, 0.5 * PERIOD_S), u_new, PERIOD_S)
    np.testing.assert_allclose(predicted, expected, rtol=0, atol=1e-12)
    t_s = 2 * PERIOD_S
    q2_ref, dq2_ref = plan.state(t_s + 1.5 * PERIOD_S)[[1, 3]]
    law = 10.0 * (q2_ref - predicted[1]) + 0.1 * (dq2_ref - predicted[3])
    assert controller.torque(t_s, x) == pytest.approx(
        law + plan.input(t_s + 1.5 * PERIOD_S), abs=2e-3
    )


def test_without_a_delay_the_law_is_the_papers():
    controller = make_controller("pd", RobotModel(), Support.HOOK_1)
    assert controller.delay is None and controller.gains.kp_nm_rad == 100.0
    plan = load_plan("BF", Support.HOOK_1)
    controller.reset(plan)
    x = plan.state(0.5) + np.array([0.0, 0.01, 0.0, 0.0])
    g = controller.gains
    expected = g.kp_nm_rad * -0.01 + plan.input(0.5)
    assert controller.torque(0.5, x) == pytest.approx(expected, abs=1e-3)


def test_the_hardware_backend_declares_one_period_of_delay():
    """What the runner hands the controllers: the backend sends each torque at the next tick."""
    from acromonk_bt.hw.backend import HwBackend

    config = parse_hw_config({"imu": {"source": "none"}})
    backend = HwBackend(config, transport=object(), imu=object())  # no bus is opened
    try:
        assert backend.actuation_delay_s == pytest.approx(config.control.period_s)
    finally:
        backend._loop.close()
    gains = pd_gains_for(RobotModel(), Support.HOOK_1, actuation_delay_s=PERIOD_S)
    assert gains.kp_nm_rad == DELAYED_KP_NM_RAD


def test_a_bf_in_the_scene_with_one_period_of_latency_lands_without_chatter():
    """single_bf with the MuJoCo actuator one period late (the virtual robot's delay)."""
    os.environ.setdefault("MUJOCO_GL", "disable")
    from acromonk_bt.sim.backend import ActuatorConfig, SimBackend, SimConfig
    from acromonk_bt.sim.scene import SceneConfig

    mission = load_mission(resource_path("trees", "single_bf.yaml"), params={"controller": "pd"})
    backend = SimBackend(
        SimConfig(
            scene=SceneConfig(ladder=mission.ladder),
            actuator=ActuatorConfig(latency_s=PERIOD_S),
        )
    )
    assert backend.actuation_delay_s == pytest.approx(PERIOD_S)
    result = Runner(mission, backend, ImuEncoderEkf(RobotModel(damping=True)), RobotModel()).run(
        seed=0
    )
    assert result.success, result.message
    # undelayed, the BF's RMS torque error is 0.15 N m; one period late without the
    # prediction 0.26-0.28 N m (seeds 0-2), the elbow ringing about the plan
    assert result.swing_metrics[0].rms_torque_nm < 0.2


def test_a_compensated_tvlqr_one_period_late_flies_the_undelayed_swing(robot):
    """On the exact model the prediction gives back the undelayed loop: the delayed run
    follows the undelayed one to within the prediction's one RK4 step per period."""
    from acromonk_bt.control.tvlqr import TVLQRController

    model = robot.pinned(Support.HOOK_1)
    plan = feasible_plan(model, X_BR0, duration_s=1.0)
    x0 = plan.x0 + np.array([0.02, 0.05, 0.0, 0.0])
    undelayed, _ = delayed_rollout(TVLQRController(model), model, plan, x0, delay_ticks=0)
    compensated = TVLQRController(model)
    compensated.compensate_delay(model, PERIOD_S, PERIOD_S)
    delayed, _ = delayed_rollout(compensated, model, plan, x0)
    # shifted by the period the torques arrive late: state k of the delayed run is state k
    # of the undelayed one, the first period (no torque yet) aside: 0.7 mrad measured;
    # uncompensated, the same delay puts it 4.8 mrad off
    assert np.abs(delayed[1:, :2] - undelayed[1:, :2]).max() < 2e-3
