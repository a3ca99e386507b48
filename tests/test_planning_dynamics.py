"""adam (CasADi, from the URDF) against Pinocchio (RobotModel) for both support arms."""

from __future__ import annotations

import numpy as np
import pytest
from adam.casadi import KinDynComputations

from acromonk_bt.identified import load_identified
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.dynamics import symbolic_dynamics, urdf_from_pinned


def _random_states(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    x = rng.uniform(-1.0, 1.0, (n, 4)) * np.array([np.pi, np.pi, 10.0, 10.0])
    return x, rng.uniform(-3.0, 3.0, n)


@pytest.mark.parametrize("damping", [False, True])
@pytest.mark.parametrize("support", list(Support))
def test_adam_dynamics_equal_pinocchio(support: Support, damping: bool):
    robot = RobotModel(damping=damping)
    pinned = robot.pinned(support)
    sym = symbolic_dynamics(robot, support)
    x, u = _random_states(40, seed=7)
    for xi, ui in zip(x, u, strict=True):
        expected = pinned.f(xi, ui)
        got = np.asarray(sym.f(xi, ui)).ravel()
        # accelerations reach ~1e3 rad/s^2 at 10 rad/s; 1e-9 is ~1e-12 relative
        np.testing.assert_allclose(got, expected, rtol=0.0, atol=1e-9)


@pytest.mark.parametrize("joints", [False, True])
@pytest.mark.parametrize("support", list(Support))
def test_adam_dynamics_follow_the_identified_inertials(support: Support, joints: bool):
    """With the identified inertials (the option the scene and the controllers read; with
    its joints, the elbow's armature and the two viscous losses too) the planner plans for
    the same robot: adam = Pinocchio, and not the URDF's robot."""
    identified = load_identified()
    robot = RobotModel(
        damping=True,
        inertial=identified.inertial,
        joints=identified.inertial_joints if joints else None,
    )
    pinned = robot.pinned(support)
    sym = symbolic_dynamics(robot, support)
    x, u = _random_states(10, seed=5)
    for xi, ui in zip(x, u, strict=True):
        np.testing.assert_allclose(np.asarray(sym.f(xi, ui)).ravel(), pinned.f(xi, ui), atol=1e-9)
    urdf = RobotModel(damping=True).pinned(support)
    assert not np.allclose(urdf.f(x[0], u[0]), pinned.f(x[0], u[0]), atol=1e-3)


@pytest.mark.parametrize("support", list(Support))
def test_swing_hook_kinematics_equal_pinocchio(support: Support):
    robot = RobotModel()
    pinned = robot.pinned(support)
    sym = symbolic_dynamics(robot, support)
    x, _ = _random_states(40, seed=3)
    for q in x[:, :2]:
        expected = pinned.frame_position(pinned.swing_hook, q)
        np.testing.assert_allclose(np.asarray(sym.swing_hook_yz(q)).ravel(), expected, atol=1e-12)


def test_generated_urdf_of_hook_1_matches_the_file():
    """The URDF writer, applied to hook_1's model, gives adam the same mass matrix as the file."""
    robot = RobotModel()
    model = robot.pinned(Support.HOOK_1).model
    joints = ["shoulder", "elbow"]
    from_file = KinDynComputations(robot.urdf_path.read_text(), joints)
    generated = KinDynComputations(urdf_from_pinned(model), joints)
    for q in _random_states(10, seed=1)[0][:, :2]:
        m_file = np.asarray(from_file.mass_matrix_fun()(np.eye(4), q))
        m_gen = np.asarray(generated.mass_matrix_fun()(np.eye(4), q))
        np.testing.assert_allclose(m_gen[6:, 6:], m_file[6:, 6:], atol=1e-12)


def test_hook_2_model_differs_from_hook_1():
    """The robot is asymmetric: the two supports must not share dynamics."""
    robot = RobotModel()
    x = np.array([0.3, -0.4, 1.0, -2.0])
    f1 = np.asarray(symbolic_dynamics(robot, Support.HOOK_1).f(x, 0.5)).ravel()
    f2 = np.asarray(symbolic_dynamics(robot, Support.HOOK_2).f(x, 0.5)).ravel()
    assert np.max(np.abs(f1[2:] - f2[2:])) > 0.1
