"""The closed chain's statics (eval/hook_statics.py) and what they say about the releases in
the mesh scene: which hook the elbow torque pushes past its groove's wrap."""

from __future__ import annotations

import math

import numpy as np
import pytest

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.eval.hook_statics import closed_chain_loads
from acromonk_bt.identified import shipped_joints
from acromonk_bt.ladder import Ladder
from acromonk_bt.model import Support
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig
from acromonk_bt.sim.sensors import SensorConfig

MOTOR_LIMIT_NM = 3.5


def _at_rest(fixed_point: FixedPoint, support: Support = Support.HOOK_1) -> SimBackend:
    scene = SceneConfig.mesh_scene(ladder=Ladder((0.0, 0.34, 0.68)))
    backend = SimBackend(SimConfig(scene=scene, sensors=SensorConfig()))
    backend.reset(InitialCondition(fixed_point, support_bar=1, support=support))
    return backend


def _groove_wrap_deg() -> float:
    """How far the mesh groove's bearing capsules reach from its apex, either side."""
    capsules = SceneConfig.mesh_scene().hook.capsules("hook_1", 0.012, 0.0)
    ends = [end for c in capsules if c.groove for end in (c.a_df, c.b_df)]
    return max(abs(math.degrees(math.atan2(f, -d))) for d, f in ends)


@pytest.mark.parametrize("fixed_point", [FixedPoint.B, FixedPoint.F])
@pytest.mark.parametrize("torque_nm", [0.0, -0.5, 0.5])
def test_the_statics_are_mujoco_s_bar_forces(fixed_point, torque_nm):
    """Both hooks on bars, a torque too small to slide either: MuJoCo's contact forces on
    each hook are the closed chain's statics to 0.05 N (the contact's softness settles within
    0.3 s; 0.05 N is 0.3 % of the robot's 16.4 N weight)."""
    backend = _at_rest(fixed_point)
    scale = shipped_joints().elbow_torque_scale
    for _ in range(90):
        backend.apply(torque_nm / scale)
        backend.step()
    truth = backend.ground_truth()
    loads = closed_chain_loads(backend.scene, backend.data, torque_nm)
    for hook in Support:
        assert np.linalg.norm(loads[hook].force_n) == pytest.approx(
            truth.bar_force_n[hook], abs=0.05
        ), hook


def test_the_fr_kick_needs_both_hooks_held_beyond_their_groove_the_support_the_more():
    """Test 4's cause (docs/fidelity.md): at the robot's FR kick (-3.5 N m, times the motor's
    identified torque scale) in F, the bar must press on the support hook 80 degrees from its
    groove's apex towards the tip and on the front hook 75 degrees towards its C, both past
    the groove's +-61 degree wrap: only friction could hold either, and the support needs
    more of it (tan 19 deg = 0.34 against tan 14 deg = 0.25), so it is the first to slide."""
    backend = _at_rest(FixedPoint.F)
    kick = -MOTOR_LIMIT_NM * shipped_joints().elbow_torque_scale
    loads = closed_chain_loads(backend.scene, backend.data, kick)
    support, front = loads[Support.HOOK_1].angle_deg, loads[Support.HOOK_2].angle_deg
    wrap = _groove_wrap_deg()
    assert 58.0 <= wrap <= 64.0  # the mesh's lips, measured 61.2 deg on the profile
    assert support > wrap + 15.0  # towards the tip
    assert front < -(wrap + 10.0)  # towards the C behind the groove
    assert support > -front + 3.0


def test_br_pushes_the_back_hook_over_its_tip_and_keeps_the_support_within_its_groove():
    """BR in B at the paper's +2.5 N m (times the torque scale): the back hook's load passes
    its tip's lip, the support's stays within its groove's wrap, which is why BR lets go of
    the bar behind without the FR problem (the support's margin is small: ~1 degree)."""
    backend = _at_rest(FixedPoint.B)
    loads = closed_chain_loads(
        backend.scene, backend.data, 2.5 * shipped_joints().elbow_torque_scale
    )
    wrap = _groove_wrap_deg()
    assert loads[Support.HOOK_2].angle_deg > wrap  # the back hook, towards its tip
    assert abs(loads[Support.HOOK_1].angle_deg) < wrap


def test_fr_asks_the_back_hook_to_hold_the_load_br_makes_it_let_go_of():
    """F from hook_1 is B from hook_2 (hook_1 on the bar behind, hook_2 ahead, the same
    shape), and FR's kick from hook_1 and BR from hook_2 turn the motor the same way (both
    negative in its convention). So the bar behind presses on the same hook, hook_1, in the
    same direction in both, FR's the further past its tip's lip: at the paper's 2.5 N m BR
    (which the robot's back hook lets go of) 4.6 degrees past the lip, at FR's 3.5 N m 19.0
    degrees. A Coulomb friction that held the support through the kick (more than tan 19
    deg = 0.34) would hold the back hook through BR (it needs less than tan 4.6 deg =
    0.08). So with rigid hooks no friction holds the robot's own support in equilibrium
    through its FR kick and still lets BR go (docs/fidelity.md, Test 4, "The robot's own
    BR says its support slides in FR")."""
    scale = shipped_joints().elbow_torque_scale
    in_f = _at_rest(FixedPoint.F, Support.HOOK_1)
    in_b = _at_rest(FixedPoint.B, Support.HOOK_2)
    assert in_f.pinned_state(Support.HOOK_1) == pytest.approx(
        in_b.pinned_state(Support.HOOK_1), abs=0.002
    )  # the same pose to 2 mrad
    wrap = _groove_wrap_deg()
    past = {}
    for name, backend, motor_nm in (("BR", in_b, -2.5), ("FR", in_f, -MOTOR_LIMIT_NM)):
        loads = closed_chain_loads(backend.scene, backend.data, motor_nm * scale)
        past[name] = loads[Support.HOOK_1].angle_deg - wrap  # towards hook_1's tip
    assert 3.0 <= past["BR"] <= 7.0
    assert 15.0 <= past["FR"] <= 22.0
    assert math.tan(math.radians(past["FR"])) > 2.5 * math.tan(math.radians(past["BR"]))
