"""PD tracking: the stabilizing sign (the paper's eq. (3) has it flipped) and the law itself."""

from __future__ import annotations

import numpy as np
import pytest
from control_support import X_BR0, feasible_plan

from acromonk_bt.control.feedforward import FeedforwardController
from acromonk_bt.control.pd import (
    KD_MARGIN,
    PDController,
    PDGains,
    floating_elbow_mobility,
    kd_limit_nms_rad,
    max_elbow_mobility,
)
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import pd_gains_for
from acromonk_bt.control.rollout import rollout, tracking_errors
from acromonk_bt.model import RobotModel, Support


@pytest.fixture(scope="module")
def model():
    return RobotModel().pinned(Support.HOOK_1)


@pytest.fixture(scope="module")
def plan(model):
    return feasible_plan(model, X_BR0, duration_s=1.0)


def test_the_law_is_kp_kd_on_the_elbow_error_plus_feedforward(plan):
    controller = PDController(PDGains(kp_nm_rad=100.0, kd_nms_rad=2.0), torque_limit_nm=50.0)
    controller.reset(plan)
    t = 0.421  # a schedule grid point (1 ms), where no interpolation error enters
    x_ref = plan.state(t)
    offset = np.array([0.3, 0.01, -2.0, 0.05])  # the shoulder error must not matter
    expected = 100.0 * -0.01 + 2.0 * -0.05 + plan.input(t)
    assert controller.torque(t, x_ref + offset) == pytest.approx(expected, abs=1e-9)
    # an elbow ahead of the plan is pushed back: negative torque for a positive q2 error
    assert controller.torque(t, x_ref + np.array([0, 0.01, 0, 0])) < plan.input(t)


@pytest.mark.parametrize("q2_offset_rad", [0.1, -0.1])
def test_a_perturbed_elbow_is_pulled_back_onto_the_plan(model, plan, q2_offset_rad):
    x0 = plan.x0 + np.array([0.0, q2_offset_rad, 0.0, 0.0])
    runs = {
        "pd": rollout(PDController(), model, plan, x0),
        "open loop": rollout(FeedforwardController(), model, plan, x0),
    }
    ref = np.array([plan.state(t) for t in runs["pd"].time_s])
    late = runs["pd"].time_s >= 0.2
    elbow_error = {k: np.abs(r.x[:, 1] - ref[:, 1]) for k, r in runs.items()}
    # with Kp = 100 the elbow closes a 0.1 rad gap within ~0.1 s and stays on the plan
    assert elbow_error["pd"][late].max() < 0.01
    assert elbow_error["open loop"][late].max() > 0.05
    shoulder_error = np.abs(runs["pd"].x[:, 0] - ref[:, 0])
    assert shoulder_error[-1] < 0.05


def test_elbow_mobility_bound_holds_along_any_state():
    robot = RobotModel()
    rng = np.random.default_rng(4)
    for support in Support:
        model = robot.pinned(support)
        b_max = max_elbow_mobility(model)
        for x in rng.uniform(-3.0, 3.0, size=(50, 4)):
            _, b = model.linearize(x, 0.0)
            assert b[3, 0] <= b_max * (1.0 + 1e-9)
        _, b = model.linearize(np.array([0.4, -0.07, 0.0, 0.0]), 0.0)
        assert b[3, 0] == pytest.approx(b_max, rel=1e-3)  # the arms nearly aligned


@pytest.mark.parametrize("support", list(Support), ids=lambda s: s.value)
def test_paper_gains_are_kept_where_stable_and_kd_is_lowered_where_not(support):
    robot = RobotModel(damping=True)  # as the plans were made
    model, plan = robot.pinned(support), load_plan("BF", support)
    period_s = 1.0 / 300.0
    paper_unstable = PDGains().kd_nms_rad > 2.0 / (period_s * max_elbow_mobility(model))
    gains = pd_gains_for(robot, support, control_rate_hz=300.0)
    assert gains.kp_nm_rad == 100.0
    # the bound of the hook free to slide in its groove (800 /(kg m^2), either support) is
    # below both pinned ones: Kd = 2 * 0.75 / (T * 800) = 0.56
    floating = 2.0 * KD_MARGIN / (period_s * floating_elbow_mobility(robot.urdf_path))
    assert floating == pytest.approx(0.5626, abs=1e-3)
    assert floating < kd_limit_nms_rad(model, period_s)
    assert gains.kd_nms_rad == pytest.approx(min(2.0, floating))
    assert paper_unstable == (support is Support.HOOK_2)
    chosen = tracking_errors(rollout(PDController(gains), model, plan, plan.x0), plan)
    assert chosen.rms_torque_nm < 0.1  # smooth: the plan's torque plus small corrections
    if paper_unstable:  # the bound is real: past it the elbow chatters at the limit
        paper = tracking_errors(rollout(PDController(), model, plan, plan.x0), plan)
        assert paper.rms_torque_nm > 1.0 and paper.max_abs_torque_nm == 3.0
