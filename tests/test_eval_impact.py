"""The catch's impact against which hooks hold (eval/impact.py): the start is the impact
asked for, the outcome is what the scene's contacts say, and the physics runs the right way
(a gentle landing is an ordinary catch, a hard one unhooks the old support)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from acromonk_bt.backend import InitialCondition
from acromonk_bt.errors import UsageError
from acromonk_bt.eval.impact import (
    NEW,
    NEW_BAR,
    OLD,
    OLD_BAR,
    FlowMargin,
    Impact,
    ImpactBench,
    ImpactResult,
    Outcome,
    flow_margins,
    plan_end_impact,
)
from acromonk_bt.sim.scene import SceneConfig

SCENES = {"default": SceneConfig, "mesh": SceneConfig.mesh_scene}


@pytest.fixture(scope="module", params=sorted(SCENES))
def bench(request) -> ImpactBench:
    return ImpactBench(SCENES[request.param]())


def test_the_start_is_the_impact_asked_for(bench):
    """The pinned model's kinematics put hook_2's groove ``standoff_m`` back from its seat
    along the approach, moving at the asked speed and direction (1e-9: exact IK), and the
    scene agrees with the model about where that groove is (0.5 mm: the mesh scene seats
    hook_1 on its groove's lips, 1.2 mm up the arm, which moves the whole robot with it)."""
    impact = Impact(0.7, -20.0)
    x0 = bench.start_state(impact)
    groove = bench.pinned.frame_position(NEW.value, x0[:2])
    velocity = bench.pinned.frame_velocity(NEW.value, x0[:2], x0[2:])
    np.testing.assert_allclose(
        groove, bench.seat_yz - bench.setup.standoff_m * impact.direction_yz, atol=1e-9
    )
    np.testing.assert_allclose(velocity, 0.7 * impact.direction_yz, atol=1e-9)
    backend = bench.backend
    backend.reset(InitialCondition(fixed_point=None, x=tuple(x0.tolist()), support_bar=OLD_BAR))
    truth = backend.ground_truth()
    np.testing.assert_allclose(truth.groove_yz_m[NEW] - truth.groove_yz_m[OLD], groove, atol=5e-4)


def test_a_gentle_landing_is_an_ordinary_catch(bench):
    """The BF plan's own end (0.34 m/s, 5 deg off straight down, no torque) lands softly:
    both hooks hold afterwards, so a BR is still needed (this is how the missions fly
    today). The ground truth says so too: hook_2 seated on bar 2, hook_1 on bar 1."""
    result = bench.fly(plan_end_impact())
    assert result.outcome is Outcome.CATCH
    assert result.seated_bar[NEW] == NEW_BAR
    assert result.seated_bar[OLD] == OLD_BAR or OLD_BAR in result.touching_bars[OLD]
    assert math.isnan(result.old_left_s)
    # the groove met the bar faster than it started (gravity over the standoff), but gently
    assert 0.3 < result.contact_speed_m_s < 0.7


def test_a_hard_landing_unhooks_the_old_support(bench):
    """1.8 m/s straight down, no torque: the impact throws hook_1 off bar 1 within 0.05 s of
    the start (the impact's doing, not a later swing), hook_2 stays seated on bar 2, and
    hook_1 ends neither seated on nor touching bar 1. Its groove stays within 10 mm of the
    seat (a landing that holds)."""
    result = bench.fly(Impact(1.8, 0.0))
    assert result.outcome is Outcome.FLOW
    assert result.old_left_s < 0.05
    assert result.seated_bar[NEW] == NEW_BAR
    assert result.seated_bar[OLD] != OLD_BAR and OLD_BAR not in result.touching_bars[OLD]
    assert result.new_dislodged_m < 0.010
    assert 1.6 < result.contact_speed_m_s < 2.2


def test_a_flowing_landing_hands_on_little_of_its_kinetic_energy(bench):
    """The same 1.8 m/s landing: the swing after it starts from about B with at most a
    tenth of the landing's kinetic energy (measured 3 %: 1.43 -> 0.04 J). The contact stops
    the new groove, and with both hooks at their bars almost every motion of the robot
    moves that groove; only a motion that lifts the old hook out of its groove is left
    (docs/impact.md, "What the landing hands on")."""
    result = bench.fly(Impact(1.8, 0.0))
    assert result.outcome is Outcome.FLOW
    assert 1.0 < result.kinetic_in_j < 2.0  # the robot turning about hook_1, its hook at 1.8 m/s
    assert result.carried_fraction < 0.1
    q1, q2, dq1, _ = result.state_out
    assert abs(q1 + 0.52) < 0.05 and abs(q2 + 1.96) < 0.05  # B on bar 2, seen from hook_2
    assert dq1 < 0.0  # turning back about the new bar: the way the old hook lets go


def test_the_hook_cannot_approach_through_its_own_shell():
    """The default scene's hand-made hook wraps its groove's mouth: an approach 60 deg off
    straight down (the sweep finds -40 deg and beyond blocked too) starts with the bar
    already inside the hook's shell, which is no impact at all (blocked), not a miss."""
    result = ImpactBench(SceneConfig()).fly(Impact(0.5, 60.0))
    assert result.outcome is Outcome.BLOCKED
    assert NEW_BAR in result.touching_bars[NEW] or result.seated_bar[NEW] == NEW_BAR


def test_impacts_outside_the_motor_and_the_plane_are_refused():
    """Every torque stays within the motor's 3.5 N m; directions beyond +-90 deg from down
    would come from below the bar."""
    with pytest.raises(UsageError, match=r"3\.5"):
        Impact(0.5, 0.0, torque_nm=-4.0)
    with pytest.raises(UsageError, match="angle"):
        Impact(0.5, 120.0)


def _result(speed: float, outcome: Outcome, dislodged_m: float = 0.002) -> ImpactResult:
    return ImpactResult(Impact(speed, 0.0), outcome, {}, {}, new_dislodged_m=dislodged_m)


def test_the_margin_runs_from_the_fastest_flow_to_the_next_fall():
    """Flows at 0.4 and 0.6 m/s, a fall at 1.0 (and one at 0.2, below, that does not count):
    0.4 m/s of margin; a column without a flow has none."""
    results = {
        (0.0, 0.0, s): _result(s, o)
        for s, o in (
            (0.2, Outcome.FALL),
            (0.4, Outcome.FLOW),
            (0.6, Outcome.FLOW),
            (0.8, Outcome.CATCH),
            (1.0, Outcome.FALL),
        )
    }
    results[(0.0, 10.0, 0.5)] = _result(0.5, Outcome.CATCH)
    (margin,) = flow_margins(results)
    assert margin == FlowMargin(0.0, 0.0, (0.4, 0.6), 1.0, 0.002)
    assert margin.margin_m_s == pytest.approx(0.4)
