"""Contact-simulation campaign (slow): BF from the BR hand-over with sigma_BR0 noise, each
controller on each support, then the hold and the paper's catch as the mission flies them
(trees/lib/brachiation.yaml); success is the swing hook seated on the bar ahead with the
support hook still on its bar. Prints our numbers beside Table IV."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from acromonk_bt.backend import InitialCondition
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import make_controller
from acromonk_bt.control.rollout import Rollout, TrackingErrors, tracking_errors
from acromonk_bt.eval.scenarios import SIGMA_BR0
from acromonk_bt.eval.starts import released_start
from acromonk_bt.hook_shell import shell_gap_m, shell_rest_yz
from acromonk_bt.ladder import DEFAULT_BAR_RADIUS_M
from acromonk_bt.model import Support, motor_sign
from acromonk_bt.sim.backend import SimBackend

SUPPORT_BAR = 2
N_TRIALS = 100
REQUIRED_LANDINGS = 95
IDLE_S, CATCH_S, CATCH_NM, SETTLE_S = 0.1, 0.1, -0.8, 0.5  # paper Sec. III-B and IV-A
# the swing node's hold (acromonk_bt.behaviors.actions.Swing), as forward_brachiation sets it
HOLD_S, TOUCH_M, HOLD_TOLERANCE_RAD = 0.4, 0.002, 0.02
FRONT_BAR_YZ = np.array([0.34, 0.0])
# Paper Table IV (robot, five BF swings): max |tau|, average RMS errors, energy per swing.
TABLE_IV = {
    "pd": TrackingErrors(0.119, 0.682, 0.709, 3.506, 1.645),
    "tvlqr": TrackingErrors(0.163, 0.952, 0.430, 3.231, 1.556),
}


@dataclass(frozen=True)
class Trial:
    landed: bool
    errors: TrackingErrors


def swing_and_catch(backend, controller, hold, plan, support, x0, seed) -> Trial:
    """One BF: the controller (fed the simulated pinned state) for T, the hold of q2 until
    the hook shell touches the bar ahead with the elbow at its end (or HOLD_S), idle, catch,
    settle: the swing node's logic, on ground truth instead of the estimate."""
    backend.reset(
        InitialCondition(fixed_point=None, support_bar=SUPPORT_BAR, support=support, x=tuple(x0)),
        seed=seed,
    )
    sign, period = motor_sign(support), backend.control_period_s
    pinned = backend.scene.robot.pinned(support)
    rest = shell_rest_yz(backend.scene.robot, DEFAULT_BAR_RADIUS_M)
    controller.reset(plan)
    hold.reset(plan)
    n = round(plan.duration_s / period)
    xs, us, touched = [], [], False
    for k in range(n + round(HOLD_S / period)):
        x = backend.pinned_state(support)
        above = pinned.frame_position(pinned.swing_hook, x[:2])[1] > FRONT_BAR_YZ[1]
        gap_m = shell_gap_m(pinned, x, rest, FRONT_BAR_YZ, DEFAULT_BAR_RADIUS_M)
        touched = touched or (above and gap_m <= TOUCH_M)
        if touched and abs(x[1] - plan.xf[1]) <= HOLD_TOLERANCE_RAD:
            break
        holding = touched or k >= n
        u = hold.torque(plan.duration_s, x) if holding else controller.torque(k * period, x)
        if not holding:
            xs.append(x)
            us.append(u)
        backend.apply(sign * u)
        backend.step()
    xs.append(backend.pinned_state(support))  # a Rollout ends with the state after its input
    for duration_s, torque_nm in ((IDLE_S, 0.0), (CATCH_S, CATCH_NM), (SETTLE_S, 0.0)):
        for _ in range(round(duration_s / period)):
            backend.apply(sign * torque_nm)
            backend.step()
    truth = backend.ground_truth()
    # the old support hook may rest beside its groove after the impact: touching its bar is
    # double support all the same (the next BR releases it)
    still_on = (
        truth.seated_bar[support] == SUPPORT_BAR or SUPPORT_BAR in truth.touching_bars[support]
    )
    landed = truth.seated_bar[support.other] == SUPPORT_BAR + 1 and still_on
    run = Rollout(np.arange(len(xs)) * period, np.array(xs), np.array(us))
    return Trial(landed, tracking_errors(run, plan))


@pytest.fixture(scope="module")
def backend():
    return SimBackend()


def deepest_penetration_m(backend, support) -> float:
    """How far the swing arm's geoms (hook and arm) sink into any bar now (0 if clear)."""
    scene, data = backend.scene, backend.data
    swing, bars = set(scene.hook_geoms[support.other]), set(scene.bar_geoms)
    depth = 0.0
    for i in range(data.ncon):
        contact = data.contact[i]
        pair = {int(contact.geom1), int(contact.geom2)}
        if pair & swing and pair & bars:
            depth = max(depth, -float(contact.dist))
    return depth


@pytest.mark.parametrize("support", list(Support), ids=lambda s: s.value)
def test_plan_replayed_kinematically_clears_the_bars(backend, support):
    """A precondition of landing: following the plan exactly, no part of the swing arm
    passes through a bar, to the plan's end (the hook above the bar ahead; the hold brings
    it down). The planner's shell clearance is what makes this hold (the groove-only
    clearance left the arm 16-17 mm inside the bar ahead)."""
    plan = load_plan("BF", support)
    worst = []
    for t in np.arange(0.0, plan.duration_s + 1e-9, 0.005):
        x = tuple(plan.state(float(t)))
        backend.reset(
            InitialCondition(fixed_point=None, support_bar=SUPPORT_BAR, support=support, x=x)
        )
        worst.append((deepest_penetration_m(backend, support), float(t)))
    depth, when = max(worst)
    assert depth <= 0.5e-3, f"{depth * 1e3:.1f} mm into a bar at t = {when:.3f} s"


# Measured (seeds 0-99): pd 99 / 100, tvlqr 100 / 99 (hook_1 / hook_2) on the 1.87 s plans
# of trajectories/BF.yaml; tvlqr on hook_2 was a strict xfail at 93 on the 1.914 s plan
# before the energy weight slowed its elbow (peak rate 9 -> 5 rad/s).
@pytest.mark.slow
@pytest.mark.parametrize(
    ("kind", "support"),
    [pytest.param(k, s, id=f"{k}-{s.value}") for k in ("pd", "tvlqr") for s in Support],
)
def test_lands_the_swing_hook_on_the_front_bar(backend, kind, support):
    robot = backend.scene.robot
    plan = load_plan("BF", support)
    controller = make_controller(kind, robot, support)
    hold = make_controller("pd", robot, support)
    # sigma_BR0 around the plan's start: the release state the scene measures (BF.yaml),
    # drawn again where it puts the swing hook inside the bar behind (eval/starts.py)
    rng = np.random.default_rng(0)
    trials = []
    for seed in range(N_TRIALS):
        x0 = released_start(backend, plan.x0, SIGMA_BR0, rng, SUPPORT_BAR, "test", support)
        trials.append(swing_and_catch(backend, controller, hold, plan, support, x0, seed))
    landed = sum(t.landed for t in trials)
    mean = {
        f: float(np.mean([getattr(t.errors, f) for t in trials]))
        for f in TrackingErrors.__dataclass_fields__
    }
    paper = TABLE_IV[kind]
    print(f"\n{kind} on {support.value}: {landed}/{N_TRIALS} landed, plan {plan.duration_s:.3f} s")
    for field, value in mean.items():
        print(f"  {field:22s} ours {value:7.3f}   paper (robot) {getattr(paper, field):7.3f}")
    assert landed >= REQUIRED_LANDINGS
