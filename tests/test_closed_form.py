"""The closed-form pinned dynamics against Pinocchio (ABA and its analytic derivatives)."""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.closed_form import ClosedFormPinned
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.resources import resource_path


def _assert_matches_pinocchio(pinned, seed: int, samples: int) -> None:
    """f, A and B of the closed form against Pinocchio's at random states and torques."""
    closed = ClosedFormPinned(pinned)
    rng = np.random.default_rng(seed)
    for _ in range(samples):
        x = rng.uniform([-np.pi, -np.pi, -10.0, -10.0], [np.pi, np.pi, 10.0, 10.0])
        u = float(rng.uniform(-5.0, 5.0))
        np.testing.assert_allclose(closed.f(x, u), pinned.f(x, u), rtol=0, atol=1e-9)
        a, b = closed.linearize(x, u)
        a_ref, b_ref = pinned.linearize(x, u)
        np.testing.assert_allclose(a, a_ref, rtol=0, atol=1e-8)
        np.testing.assert_allclose(b, b_ref, rtol=0, atol=1e-9)


@pytest.mark.parametrize("urdf", ["acromonk.urdf", "acromonk_symmetric.urdf"])
@pytest.mark.parametrize("damping", [False, True])
@pytest.mark.parametrize("support", [Support.HOOK_1, Support.HOOK_2])
def test_closed_form_matches_pinocchio(urdf, damping, support):
    """f, A = df/dx and B = df/du over the whole state space the robot visits (any angle,
    rates up to 10 rad/s, the motor's torque range): equal to round-off. The accelerations
    are O(100) rad/s^2, so 1e-9 is ~1e-11 relative."""
    pinned = RobotModel(resource_path("models", "urdf", urdf), damping=damping).pinned(support)
    _assert_matches_pinocchio(pinned, seed=7, samples=100)


@pytest.mark.parametrize("support", [Support.HOOK_1, Support.HOOK_2])
def test_closed_form_carries_the_identified_arms_and_armature(support):
    """The base-parameters option (the regression's arms, the elbow's armature, torque
    scale and refitted viscous losses): the closed form is still Pinocchio's to round-off."""
    from acromonk_bt.identified import base_parameters_option

    arms, joints = base_parameters_option()
    pinned = RobotModel(damping=True, inertial=arms, joints=joints).pinned(support)
    assert pinned.model.armature[1] == joints.elbow_armature_kg_m2 > 0.0
    assert pinned.torque_scale == joints.elbow_torque_scale != 1.0
    _assert_matches_pinocchio(pinned, seed=3, samples=50)


def test_jacobian_matches_finite_differences():
    """The analytic A against central differences of f (independent of Pinocchio's)."""
    closed = ClosedFormPinned(RobotModel(damping=True).pinned(Support.HOOK_2))
    x, u, eps = np.array([0.4, -1.1, 2.0, -3.0]), 0.7, 1e-6
    a, _ = closed.linearize(x, u)
    numeric = np.column_stack(
        [(closed.f(x + eps * e, u) - closed.f(x - eps * e, u)) / (2 * eps) for e in np.eye(4)]
    )
    np.testing.assert_allclose(a, numeric, rtol=0, atol=1e-5)
