"""Contact-simulation campaign (slow): BF from the BR hand-over with sigma_BR0 noise, each
controller on each support, then the paper's catch; success is the swing hook seated on the
bar ahead with the support hook still on its bar. Prints our numbers beside Table IV."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest
from control_support import br_initial_states

from acromonk_bt.backend import InitialCondition
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import make_controller
from acromonk_bt.control.rollout import Rollout, TrackingErrors, tracking_errors
from acromonk_bt.model import Support, motor_sign
from acromonk_bt.sim.backend import SimBackend

SUPPORT_BAR = 2
N_TRIALS = 100
REQUIRED_LANDINGS = 95
IDLE_S, CATCH_S, CATCH_NM, SETTLE_S = 0.1, 0.1, -0.8, 0.5  # paper Sec. III-B and IV-A
# Paper Table IV (robot, five BF swings): max |tau|, average RMS errors, energy per swing.
TABLE_IV = {
    "pd": TrackingErrors(0.119, 0.682, 0.709, 3.506, 1.645),
    "tvlqr": TrackingErrors(0.163, 0.952, 0.430, 3.231, 1.556),
}


@dataclass(frozen=True)
class Trial:
    landed: bool
    errors: TrackingErrors


def swing_and_catch(backend, controller, plan, support, x0, seed) -> Trial:
    """One BF: the controller (fed the simulated pinned state) for T, idle, catch, settle."""
    backend.reset(
        InitialCondition(fixed_point=None, support_bar=SUPPORT_BAR, support=support, x=tuple(x0)),
        seed=seed,
    )
    sign, period = motor_sign(support), backend.control_period_s
    controller.reset(plan)
    n = round(plan.duration_s / period)
    xs, us = np.empty((n + 1, 4)), np.empty(n)
    for k in range(n):
        xs[k] = backend.pinned_state(support)
        us[k] = controller.torque(k * period, xs[k])
        backend.apply(sign * us[k])
        backend.step()
    xs[n] = backend.pinned_state(support)
    for duration_s, torque_nm in ((IDLE_S, 0.0), (CATCH_S, CATCH_NM), (SETTLE_S, 0.0)):
        for _ in range(round(duration_s / period)):
            backend.apply(sign * torque_nm)
            backend.step()
    seated = backend.ground_truth().seated_bar
    landed = seated == {support: SUPPORT_BAR, support.other: SUPPORT_BAR + 1}
    run = Rollout(np.arange(n + 1) * period, xs, us)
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


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="measured: the swing arm sinks 16-17 mm into the front bar ~0.12 s before T",
)
@pytest.mark.parametrize("support", list(Support), ids=lambda s: s.value)
def test_plan_replayed_kinematically_clears_the_bars_until_arrival(backend, support):
    """A precondition of landing: following the plan exactly, no part of the swing arm
    passes through a bar before the last 50 ms (the arrival onto the bar ahead)."""
    plan = load_plan("BF", support)
    worst = []
    for t in np.arange(0.0, plan.duration_s - 0.05, 0.005):
        x = tuple(plan.state(float(t)))
        backend.reset(
            InitialCondition(fixed_point=None, support_bar=SUPPORT_BAR, support=support, x=x)
        )
        worst.append((deepest_penetration_m(backend, support), float(t)))
    depth, when = max(worst)
    assert depth <= 0.5e-3, f"{depth * 1e3:.1f} mm into a bar at t = {when:.3f} s"


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason=(
        "0/100 landings (measured): the BF plans' swing arm passes through the front bar's "
        "MuJoCo geometry near T (the planner's bar clearance is a 1 cm point constraint on "
        "the groove, the hook outline is 35 mm) and the plans ignore the joint damping the "
        "scene has; needs issue 4/3 changes, not controller changes"
    ),
)
@pytest.mark.parametrize("support", list(Support), ids=lambda s: s.value)
@pytest.mark.parametrize("kind", ["pd", "tvlqr"])
def test_lands_the_swing_hook_on_the_front_bar(backend, kind, support):
    robot = backend.scene.robot
    plan = load_plan("BF", support)
    controller = make_controller(kind, robot, support)
    trials = [
        swing_and_catch(backend, controller, plan, support, x0, seed)
        for seed, x0 in enumerate(br_initial_states(N_TRIALS, seed=0))
    ]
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
