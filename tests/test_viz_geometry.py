"""The drawn robot against Pinocchio's kinematics and the MuJoCo scene's hook capsules."""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.viz.geometry import RobotDrawing, _rotate


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


@pytest.mark.parametrize("support", list(Support))
def test_closed_form_joints_match_pinocchio(model, support):
    drawing = RobotDrawing(model, 0.012)
    pinned = model.pinned(support)
    rng = np.random.default_rng(3)
    x = rng.uniform(-3.0, 3.0, (20, 4))
    origin = rng.uniform(-1.0, 1.0, (20, 2))
    code = 1 if support is Support.HOOK_1 else 2
    joints = drawing.joints(np.full(20, code), x, origin)
    for i in range(20):
        q = x[i, :2]
        np.testing.assert_allclose(joints[support.value][i], origin[i], atol=1e-12)
        np.testing.assert_allclose(
            joints["elbow"][i], origin[i] + pinned.joint_position(2, q), atol=1e-12
        )
        np.testing.assert_allclose(
            joints[support.other.value][i],
            origin[i] + pinned.frame_position(support.other.value, q),
            atol=1e-12,
        )


@pytest.mark.parametrize("support", list(Support))
def test_hook_outlines_lie_on_the_sim_capsules(model, support):
    """Each outline segment's midpoint is the centre of the scene's capsule for it."""
    backend = SimBackend(SimConfig())
    backend.reset(InitialCondition(fixed_point=FixedPoint.B, support_bar=1, support=support))
    truth = backend.ground_truth()
    scene, data = backend.scene, backend.data
    drawing = RobotDrawing(model, scene.ladder.radius_m)
    qpos = truth.qpos
    x1 = np.array([[qpos[2], qpos[3], 0.0, 0.0]])
    joints = drawing.joints(np.array([1]), x1, qpos[None, :2])
    for hook in Support:
        groove = joints[hook.value]
        np.testing.assert_allclose(groove[0], truth.groove_yz_m[hook], atol=1e-9)
        angle = drawing.hook_angle(hook, groove, joints["elbow"])
        df = drawing.outline_df(hook)
        outline = groove + _rotate(df, np.full(len(df), angle[0]))
        middles = 0.5 * (outline[1:] + outline[:-1])
        centres = np.array(
            [
                data.geom_xpos[scene.model.geom(f"{hook.value}_hook_{i}").id][1:3]
                for i in range(len(middles))
            ]
        )
        np.testing.assert_allclose(middles, centres, atol=1e-6)
