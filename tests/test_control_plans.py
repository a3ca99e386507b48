"""Which plan and which model a swing controller uses, for either support arm."""

from __future__ import annotations

import numpy as np
import pytest
from control_support import BACK_BAR_YZ, FRONT_BAR_YZ, X_BR0, swing_hook_distance_m

from acromonk_bt.control import plans
from acromonk_bt.control.feedforward import FeedforwardController
from acromonk_bt.control.pd import PDController
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import make_controller
from acromonk_bt.control.tvlqr import TVLQRController
from acromonk_bt.errors import UsageError
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.config import default_config_path, load_config
from acromonk_bt.resources import resource_path


@pytest.fixture(scope="module")
def robot():
    return RobotModel(damping=True)  # as the BF plans were made (trajectories/BF.yaml)


@pytest.mark.parametrize("support", list(Support), ids=lambda s: s.value)
def test_each_support_has_its_own_bf_plan_from_back_to_front_bar(robot, support):
    plan = load_plan("BF", support)
    model = robot.pinned(support)
    # the release state the scene measures for this support, within ~3 sigma_BR0 of x_BR0
    # in the angles (the rates differ more: trajectories/BF.yaml)
    x0_by_support = load_config(default_config_path("BF")).x0_by_support
    assert x0_by_support is not None
    np.testing.assert_allclose(plan.x0, x0_by_support[support.value], atol=1e-9)
    np.testing.assert_allclose(plan.x0[:2], X_BR0[:2], atol=0.11)
    # pinned coordinates are the same geometry for either support: back bar to front bar
    assert swing_hook_distance_m(model, plan.x0, BACK_BAR_YZ) < 0.04
    assert swing_hook_distance_m(model, plan.xf, FRONT_BAR_YZ) < 0.04
    # planned for this support's dynamics: the unactuated shoulder needs no torque
    k = len(plan.time_s) // 3
    shoulder, _ = model.inverse_dynamics(plan.x[k, :2], plan.x[k, 2:], plan.xdot[k, 2:])
    assert abs(shoulder) < 0.1


def test_the_arms_differ_so_their_plans_differ():
    hook_1, hook_2 = load_plan("BF", Support.HOOK_1), load_plan("BF", Support.HOOK_2)
    assert hook_1.duration_s != hook_2.duration_s or not np.allclose(hook_1.u_nm, hook_2.u_nm)


def test_authors_approach_flies_the_hook_1_plan_for_both():
    authors = load_plan("BF", Support.HOOK_2, use_hook_1_plan_for_both=True)
    own_hook_1 = load_plan("BF", Support.HOOK_1)
    np.testing.assert_array_equal(authors.x, own_hook_1.x)
    np.testing.assert_array_equal(authors.u_nm, own_hook_1.u_nm)


def test_a_missing_plan_is_a_one_line_usage_error_listing_what_exists():
    with pytest.raises(UsageError) as info:
        load_plan("XY", Support.HOOK_1)
    message = str(info.value)
    assert "XY.hook_1.csv" in message and "BF.hook_1" in message and "\n" not in message


def test_an_unknown_support_is_a_usage_error():
    with pytest.raises(UsageError, match="unknown support 'hook_3'"):
        load_plan("BF", "hook_3")


def test_a_broken_plan_file_is_a_usage_error_naming_the_file(tmp_path, monkeypatch):
    (tmp_path / "trajectories").mkdir()
    bad = tmp_path / "trajectories" / "BF.hook_1.csv"
    bad.write_text("time_s,q1,q2,dq1,dq2,u_nm\n0,0,0,0,0,0\n0,0,0,0,0,0\n")
    monkeypatch.setattr(plans, "resource_path", lambda *p: tmp_path.joinpath(*p))
    with pytest.raises(UsageError, match=r"BF\.hook_1\.csv: time does not increase"):
        load_plan("BF", Support.HOOK_1)
    assert resource_path("trajectories").is_dir()


@pytest.mark.parametrize("support", list(Support), ids=lambda s: s.value)
def test_registry_builds_each_kind_with_the_right_model(robot, support):
    assert isinstance(make_controller("pd", robot, support), PDController)
    assert isinstance(make_controller("feedforward", robot, support), FeedforwardController)
    own = make_controller("tvlqr", robot, support)
    authors = make_controller("tvlqr", robot, support, use_hook_1_plan_for_both=True)
    assert isinstance(own, TVLQRController) and own.model is robot.pinned(support)
    assert authors.model is robot.pinned(Support.HOOK_1)
    with pytest.raises(UsageError, match="unknown kind 'lqr'"):
        make_controller("lqr", robot, support)
