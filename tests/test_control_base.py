"""The controller contract: refusals at reset, saturation, faults, and the O(1) schedule."""

from __future__ import annotations

import logging
import math

import numpy as np
import pytest

from acromonk_bt.control.base import Controller
from acromonk_bt.control.feedforward import FeedforwardController
from acromonk_bt.control.pd import PDController, PDGains
from acromonk_bt.control.schedule import Schedule, grid_times, sample_plan, sampled_plan
from acromonk_bt.trajectory import InvalidTrajectoryError, Trajectory


def swing_like_plan(duration_s: float = 1.0, n: int = 21) -> Trajectory:
    """A smooth plan with non-zero curvature in every column (5 Hz-ish content)."""
    t = np.linspace(0.0, duration_s, n)
    q1, q2 = 0.6 * np.sin(3.0 * t), 1.5 * np.cos(2.0 * t)
    dq1, dq2 = 1.8 * np.cos(3.0 * t), -3.0 * np.sin(2.0 * t)
    return Trajectory(t, np.column_stack([q1, q2, dq1, dq2]), 0.8 * np.sin(4.0 * t))


class Constant(Controller):
    """A controller returning a fixed value, to exercise the base class alone."""

    def __init__(self, value: float, torque_limit_nm: float = 3.0) -> None:
        super().__init__(torque_limit_nm)
        self.value = value

    def _compute(self, t_s: float, x: np.ndarray) -> float:
        return self.value


@pytest.mark.parametrize(
    ("time_s", "x", "expected"),
    [
        ([0.0, 0.2, 0.2], np.zeros((3, 4)), "does not increase at sample 2"),
        ([0.0, 0.1, 0.2], np.full((3, 4), np.nan), "NaN"),
        ([0.0, 0.1, 0.2], np.zeros((3, 3)), "4 columns"),
    ],
)
def test_bad_plans_are_refused_with_one_line(time_s, x, expected):
    with pytest.raises(InvalidTrajectoryError) as info:
        PDController().reset(Trajectory(time_s, x, np.zeros(3)))
    assert expected in str(info.value) and "\n" not in str(info.value)


@pytest.mark.parametrize("plan", [None, np.zeros((5, 6)), "BF.hook_1.csv"])
def test_reset_refuses_anything_but_a_trajectory(plan):
    with pytest.raises(InvalidTrajectoryError, match=r"PDController\.reset") as info:
        PDController().reset(plan)
    assert "\n" not in str(info.value)


def test_torque_before_reset_and_wrong_state_shape_are_errors():
    controller = PDController()
    with pytest.raises(RuntimeError, match="before reset"):
        controller.torque(0.0, np.zeros(4))
    controller.reset(swing_like_plan())
    with pytest.raises(ValueError, match="shape"):
        controller.torque(0.0, np.zeros(3))


@pytest.mark.parametrize("value", [10.0, -10.0, 1.25])
def test_output_is_saturated_at_the_limit(value):
    controller = Constant(value, torque_limit_nm=2.5)
    controller.reset(swing_like_plan())
    assert controller.torque(0.1, np.zeros(4)) == pytest.approx(max(min(value, 2.5), -2.5))


def test_nan_state_gives_zero_torque_and_a_logged_fault(caplog):
    controller = PDController()
    controller.reset(swing_like_plan())
    x = np.array([0.1, np.nan, 0.0, 0.0])
    with caplog.at_level(logging.ERROR, logger="acromonk_bt.control.base"):
        assert controller.torque(0.3, x) == 0.0
        assert controller.torque(math.inf, np.zeros(4)) == 0.0
    assert controller.fault_count == 2 and "non-finite" in controller.last_fault
    assert sum("controller fault" in r.message for r in caplog.records) == 2
    # a finite state afterwards is served normally; reset clears the last fault
    assert controller.torque(0.3, np.zeros(4)) != 0.0
    controller.reset(swing_like_plan())
    assert controller.last_fault is None


def test_non_finite_result_is_a_fault_too():
    controller = Constant(math.nan)
    controller.reset(swing_like_plan())
    assert controller.torque(0.0, np.zeros(4)) == 0.0
    assert "computed nan" in controller.last_fault


def test_invalid_configuration_is_refused():
    with pytest.raises(ValueError, match="torque_limit_nm"):
        PDController(torque_limit_nm=0.0)
    with pytest.raises(ValueError, match="kp_nm_rad"):
        PDGains(kp_nm_rad=-1.0)


def test_schedule_reproduces_the_plan_splines_between_grid_points():
    plan = swing_like_plan()
    times = grid_times(plan.duration_s, 1e-3)
    states, inputs = sample_plan(plan, times)
    schedule = Schedule(times, np.column_stack([states, inputs]))
    for t in np.linspace(0.0, plan.duration_s, 97) + 3.3e-4:
        row = schedule.at(float(t))
        # linear interpolation of 1 ms samples: error <= h^2/8 max|x''| ~ 1e-6 here
        np.testing.assert_allclose(row[:4], plan.state(float(t)), atol=5e-5)
        assert row[4] == pytest.approx(plan.input(float(t)), abs=5e-5)
    assert schedule.at(-1.0) == pytest.approx([*plan.x0, plan.u_nm[0]])
    assert schedule.at(5.0) == pytest.approx([*plan.xf, plan.u_nm[-1]])
    assert schedule.index(0.5004) == 500


def test_feedforward_replays_the_plan_input():
    plan = swing_like_plan()
    controller = FeedforwardController()
    controller.reset(plan)
    for t in (0.0, 0.123, 0.77):
        assert controller.torque(t, np.full(4, 9.0)) == pytest.approx(plan.input(t), abs=1e-5)
    np.testing.assert_allclose(controller.desired(0.5), plan.state(0.5))


def test_sampled_plans_are_shared_by_content_and_read_only():
    plan = swing_like_plan()
    again = Trajectory(plan.time_s.copy(), plan.x.copy(), plan.u_nm.copy(), plan.xdot.copy())
    first, second = sampled_plan(plan, 1e-3), sampled_plan(again, 1e-3)
    assert all(a is b for a, b in zip(first, second, strict=True))
    assert not first[1].flags.writeable
    assert sampled_plan(plan, 2e-3)[0].size == 501


def test_a_second_reset_with_the_same_plan_only_restarts_the_swing():
    """The per-plan work runs at the first reset (a node's setup), not at every swing's
    start: the same plan again keeps the schedule object and gives the same torques
    (exactly: nothing is recomputed); another plan is prepared afresh."""
    plan, other = swing_like_plan(), swing_like_plan(duration_s=1.5)
    controller, fresh = PDController(), PDController()
    controller.reset(plan)
    schedule = controller._schedule
    controller.reset(plan)
    assert controller._schedule is schedule
    fresh.reset(plan)
    rng = np.random.default_rng(0)
    for t in rng.uniform(0.0, 1.0, 50):
        x = rng.normal(size=4)
        assert controller.torque(float(t), x) == fresh.torque(float(t), x)
    controller.reset(other)
    assert controller._schedule is not schedule
    assert controller._schedule.duration_s == pytest.approx(1.5)
