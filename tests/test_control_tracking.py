"""Acceptance on the contact-free model: PD and TVLQR fly our BF plans from the BR hand-over
(the release state the scene measures, with the paper's sigma_BR0 spread), on either
support arm, at 300 Hz with a zero-order hold; the authors' one-plan-for-both fallback is
flown and compared too."""

from __future__ import annotations

import numpy as np
import pytest
from control_support import (
    CATCH_DISTANCE_M,
    br_initial_states,
    closest_approach_m,
)

from acromonk_bt.control.feedforward import FeedforwardController
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import make_controller
from acromonk_bt.control.rollout import rollout, tracking_errors
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.trajectory import Trajectory

RMS_POSITION_LIMIT_RAD = 0.05
KINDS = ("pd", "tvlqr")


@pytest.fixture(scope="module")
def robot():
    """Damped, as the plans were made and as the scene is (trajectories/BF.yaml)."""
    return RobotModel(damping=True)


def release_states(n_trials: int, seed: int, support: Support) -> np.ndarray:
    """sigma_BR0 draws around the plan's start: the release state the scene measures."""
    return br_initial_states(n_trials, seed, mean=load_plan("BF", support).x0)


def fly(robot, kind, support, x0s, use_hook_1_plan_for_both=False, plan=None):
    """RMS position errors and closest approaches to the front bar over the trials."""
    model = robot.pinned(support)
    plan = plan if plan is not None else load_plan("BF", support, use_hook_1_plan_for_both)
    controller = make_controller(kind, robot, support, use_hook_1_plan_for_both)
    rms, approach = [], []
    for x0 in x0s:
        run = rollout(controller, model, plan, x0, duration_s=plan.duration_s + 0.1)
        rms.append(tracking_errors(run, plan).rms_position_rad)
        approach.append(closest_approach_m(model, run, plan))
        assert controller.fault_count == 0
    return np.array(rms), np.array(approach)


def check_acceptance(rms, approach):
    assert rms.max() <= RMS_POSITION_LIMIT_RAD, f"worst RMS {rms.max():.4f} rad"
    assert approach.max() <= CATCH_DISTANCE_M, f"worst closest approach {approach.max():.4f} m"


@pytest.mark.parametrize("support", list(Support), ids=lambda s: s.value)
@pytest.mark.parametrize("kind", KINDS)
def test_tracks_bf_from_br_noise_10_trials(robot, kind, support):
    check_acceptance(*fly(robot, kind, support, release_states(10, 1, support)))


@pytest.mark.slow
@pytest.mark.parametrize("support", list(Support), ids=lambda s: s.value)
@pytest.mark.parametrize("kind", KINDS)
def test_tracks_bf_from_br_noise_100_trials(robot, kind, support):
    check_acceptance(*fly(robot, kind, support, release_states(100, 0, support)))


@pytest.mark.parametrize("support", list(Support), ids=lambda s: s.value)
@pytest.mark.parametrize("offset", [[0.1, 0, 0, 0], [0, 0.1, 0, 0]], ids=["q1", "q2"])
def test_tvlqr_error_decays_faster_than_open_loop_on_bf(robot, support, offset):
    model = robot.pinned(support)
    plan = load_plan("BF", support)
    x0 = plan.x0 + np.array(offset)
    runs = {
        "tvlqr": rollout(make_controller("tvlqr", robot, support), model, plan, x0),
        "open loop": rollout(FeedforwardController(), model, plan, x0),
    }
    ref = np.array([plan.state(t) for t in runs["tvlqr"].time_s])
    error = {k: np.linalg.norm((r.x - ref)[:, :2], axis=1) for k, r in runs.items()}
    t = runs["tvlqr"].time_s
    second_half = t >= plan.duration_s / 2
    # measured on the damped 1.9 s plans (q1 offset): second half 0.043 vs 0.063 rad, end
    # 0.070 vs 0.199 (hook_1), 0.049 vs 0.075 and 0.093 vs 0.278 (hook_2); the damped,
    # 40-knot plans are closer to physics, so open loop drifts less than it did on the
    # undamped 20-knot ones
    assert error["tvlqr"][second_half].mean() < 0.8 * error["open loop"][second_half].mean()
    assert error["tvlqr"][-1] < 0.5 * error["open loop"][-1]
    if offset[1]:  # the elbow error falls from 0.1 to < 0.03 rad within 0.3 s (measured 0.024)
        elbow_error = np.abs(runs["tvlqr"].x[:, 1] - ref[:, 1])
        assert elbow_error[t >= 0.3].max() < 0.03
    else:  # the paper's Q weights q1 at 0.01: the shoulder error is bounded, not removed
        # (TVLQR never above its 0.1 rad start; open loop 0.199 / 0.278 rad at the end)
        assert error["tvlqr"].max() < 0.15 < error["open loop"].max()


def test_authors_approach_hook_1_plan_for_both_arms(robot):
    """Flying hook_1's plan (and gains) hanging from hook_2: PD copes, TVLQR is worse than
    with hook_2's own plan, which is why each support has its own plans."""
    x0s = release_states(10, 2, Support.HOOK_1)  # hook_1's plan starts at hook_1's release
    rms_pd, approach_pd = fly(robot, "pd", Support.HOOK_2, x0s, use_hook_1_plan_for_both=True)
    check_acceptance(rms_pd, approach_pd)
    rms_authors, _ = fly(robot, "tvlqr", Support.HOOK_2, x0s, use_hook_1_plan_for_both=True)
    rms_own, _ = fly(robot, "tvlqr", Support.HOOK_2, x0s)
    assert rms_own.mean() < 0.5 * rms_authors.mean()


@pytest.mark.parametrize("kind", KINDS)
def test_tracks_the_authors_drake_plan_too(kind, upstream_dir):
    plan = Trajectory.from_upstream_csv(upstream_dir / "trajectories" / "BF_traj.csv")
    robot = RobotModel()  # the authors planned without damping, from x_BR0
    rms, approach = fly(robot, kind, Support.HOOK_1, br_initial_states(10, seed=3), plan=plan)
    check_acceptance(rms, approach)
