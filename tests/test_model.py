"""RobotModel against closed forms, the authors' URDF, finite differences and physics."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from acromonk_bt.errors import UsageError
from acromonk_bt.model import (
    RobotModel,
    Support,
    motor_sign,
    switch_support,
    wrap_angle,
)
from acromonk_bt.resources import symmetric_urdf

G = 9.81  # Pinocchio's default gravity magnitude
SUPPORTS = (Support.HOOK_1, Support.HOOK_2)


@pytest.fixture(scope="module")
def measured() -> RobotModel:
    return RobotModel()


@pytest.fixture(scope="module")
def symmetric() -> RobotModel:
    return RobotModel(symmetric_urdf())


def random_states(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-math.pi, math.pi, (n, 2)), rng.uniform(-8.0, 8.0, (n, 2))])


def spong_acrobot(q: np.ndarray, dq: np.ndarray, p: dict[str, float]):
    """M, C(q,dq) dq and g(q) of the acrobot (Spong 1995), q1 from the downward vertical."""
    m1, m2, l1, lc1, lc2, i1, i2 = (p[k] for k in ("m1", "m2", "l1", "lc1", "lc2", "I1", "I2"))
    c2, s2 = math.cos(q[1]), math.sin(q[1])
    m11 = i1 + i2 + m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2)
    m12 = i2 + m2 * (lc2**2 + l1 * lc2 * c2)
    m22 = i2 + m2 * lc2**2
    h = m2 * l1 * lc2 * s2
    coriolis = np.array([-h * (2 * dq[0] * dq[1] + dq[1] ** 2), h * dq[0] ** 2])
    gravity = np.array(
        [
            (m1 * lc1 + m2 * l1) * G * math.sin(q[0]) + m2 * lc2 * G * math.sin(q[0] + q[1]),
            m2 * lc2 * G * math.sin(q[0] + q[1]),
        ]
    )
    return np.array([[m11, m12], [m12, m22]]), coriolis, gravity


# Paper Fig. 4: l = 0.31 m, lc = 0.16 m from the bar-side end, m = 0.63 kg; inertia from
# the URDF's comment (the authors' lumped arm about the rotation axis).
SYMMETRIC = {"m1": 0.63, "m2": 0.63, "l1": 0.31, "lc1": 0.16, "lc2": 0.31 - 0.16}
SYMMETRIC |= {"I1": 0.00412099, "I2": 0.00412099}


def test_symmetric_model_matches_spong_closed_form(symmetric):
    pinned = symmetric.pinned(Support.HOOK_1)
    for x in random_states(120):
        q, dq = x[:2], x[2:]
        m_ref, c_ref, g_ref = spong_acrobot(q, dq, SYMMETRIC)
        np.testing.assert_allclose(pinned.mass_matrix(q), m_ref, atol=1e-9)
        np.testing.assert_allclose(pinned.coriolis_matrix(q, dq) @ dq, c_ref, atol=1e-9)
        np.testing.assert_allclose(pinned.gravity(q), g_ref, atol=1e-9)


def test_symmetric_model_is_the_same_from_either_hook(symmetric):
    hook_1, hook_2 = symmetric.pinned(Support.HOOK_1), symmetric.pinned(Support.HOOK_2)
    for x in random_states(20, seed=1):
        np.testing.assert_allclose(hook_1.f(x, 0.7), hook_2.f(x, 0.7), atol=1e-9)


def _authors_model(upstream_dir: Path) -> pin.Model:
    """The authors' URDF as Pinocchio loads it once its undeclared `world` link is added."""
    xml = (upstream_dir / "models" / "acromonk.urdf").read_text()
    xml = xml.replace('name="acromonk">', 'name="acromonk">\n  <link name="world"/>', 1)
    return pin.buildModelFromXML(xml)


def test_measured_model_matches_the_authors_urdf(measured, upstream_dir):
    theirs = _authors_model(upstream_dir)
    their_data = theirs.createData()
    # Their shoulder is turned by -1.5708 instead of -pi/2: the same pose is 3.67e-6 rad on.
    zero_offset = 1.5708 - math.pi / 2
    pinned = measured.pinned(Support.HOOK_1)
    for x in random_states(120, seed=2):
        q = x[:2]
        q_theirs = q + np.array([zero_offset, 0.0])
        np.testing.assert_allclose(
            pinned.mass_matrix(q), pin.crba(theirs, their_data, q_theirs), atol=1e-6
        )
        np.testing.assert_allclose(
            pinned.gravity(q),
            pin.computeGeneralizedGravity(theirs, their_data, q_theirs),
            atol=1e-6,
        )


def test_measured_arms_are_the_authors_numbers(measured):
    arm_1, arm_2 = measured.arms()
    assert arm_1.mass_kg == pytest.approx(1.0419)
    assert arm_1.com_from_hook_m == pytest.approx(0.234, abs=1e-3)
    assert arm_2.mass_kg == pytest.approx(0.631065)  # link_2 + hook_2 + imu, as their MJCF
    assert arm_2.com_from_elbow_m == pytest.approx(0.125, abs=1e-3)
    # about x, against the MJCF's principal value 0.00412099 (its axes are 2 deg off x)
    assert arm_2.inertia_about_com_kg_m2 == pytest.approx(0.00412099, rel=1e-3)
    assert measured.elbow_effort_limit_nm == 16.0
    assert measured.elbow_velocity_limit_rad_s == 40.0


def _rk4(f, x: np.ndarray, dt: float) -> np.ndarray:
    k1 = f(x)
    k2 = f(x + 0.5 * dt * k1)
    k3 = f(x + 0.5 * dt * k2)
    k4 = f(x + dt * k3)
    return x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


@pytest.mark.parametrize("support", SUPPORTS)
def test_unactuated_rollout_conserves_energy(measured, support):
    pinned = measured.pinned(support)
    x = np.array([0.6, -1.0, 0.0, 2.0])
    energy_0 = pinned.total_energy(x)
    drift = 0.0
    for _ in range(5000):  # 5 s at dt = 1 ms
        x = _rk4(lambda s: pinned.f(s, 0.0), x, 1e-3)
        drift = max(drift, abs(pinned.total_energy(x) - energy_0))
    assert drift < 1e-6
    assert abs(x[2]) + abs(x[3]) > 0.1  # it really swung


def test_damping_dissipates_energy():
    damped = RobotModel(damping=True).pinned(Support.HOOK_1)
    x = np.array([0.6, -1.0, 0.0, 2.0])
    energy_0 = damped.total_energy(x)
    for _ in range(2000):
        x = _rk4(lambda s: damped.f(s, 0.0), x, 1e-3)
    assert damped.total_energy(x) < energy_0 - 0.01
    np.testing.assert_allclose(damped.damping_nms_rad, [0.044, 0.06])


@pytest.mark.parametrize("damping", [False, True])
@pytest.mark.parametrize("support", SUPPORTS)
def test_linearization_matches_finite_differences(support, damping):
    pinned = RobotModel(damping=damping).pinned(support)
    eps = 1e-6
    for x in random_states(10, seed=3):
        u = 1.3
        A, B = pinned.linearize(x, u)
        A_fd = np.column_stack(
            [(pinned.f(x + eps * e, u) - pinned.f(x - eps * e, u)) / (2 * eps) for e in np.eye(4)]
        )
        B_fd = (pinned.f(x, u + eps) - pinned.f(x, u - eps)) / (2 * eps)
        np.testing.assert_allclose(A, A_fd, atol=1e-5, rtol=1e-6)
        np.testing.assert_allclose(B[:, 0], B_fd, atol=1e-5, rtol=1e-6)


def test_inverse_dynamics_inverts_forward_dynamics(measured):
    pinned = measured.pinned(Support.HOOK_2)
    for x in random_states(10, seed=4):
        ddq = pinned.f(x, -0.4)[2:]
        np.testing.assert_allclose(
            pinned.inverse_dynamics(x[:2], x[2:], ddq), [0.0, -0.4], atol=1e-9
        )


@pytest.mark.parametrize("support", SUPPORTS)
def test_inverse_kinematics_round_trip(measured, support):
    pinned = measured.pinned(support)
    rng = np.random.default_rng(5)
    for _ in range(50):
        radius = rng.uniform(0.05, pinned.reach_m - 1e-3)
        angle = rng.uniform(-math.pi, math.pi)
        target = radius * np.array([math.cos(angle), math.sin(angle)])
        for elbow_up in (True, False):
            q = pinned.inverse_kinematics(target, elbow_up=elbow_up)
            np.testing.assert_allclose(
                pinned.frame_position(pinned.swing_hook, q), target, atol=1e-9
            )
        velocity = rng.uniform(-1.0, 1.0, 2)
        dq = pinned.inverse_kinematics_velocity(q, velocity)
        np.testing.assert_allclose(
            pinned.frame_velocity(pinned.swing_hook, q, dq), velocity, atol=1e-9
        )


def test_inverse_kinematics_reaches_the_bars_like_the_paper(measured):
    """The paper's fixed points B and F put the swing hook near the bars 0.34 m away."""
    pinned = measured.pinned(Support.HOOK_1)
    q_back = pinned.inverse_kinematics(np.array([-0.34, 0.0]))
    q_front = pinned.inverse_kinematics(np.array([0.34, 0.0]))
    # ZB's target (-0.5585, -1.9722) and ZF's (0.6807, 1.9199) stop short of the groove.
    np.testing.assert_allclose(q_back, [-0.5585, -1.9722], atol=0.06)
    np.testing.assert_allclose(q_front, [0.6807, 1.9199], atol=0.09)


def test_unreachable_target_is_refused(measured):
    pinned = measured.pinned(Support.HOOK_1)
    with pytest.raises(ValueError, match="reaches"):
        pinned.inverse_kinematics(np.array([0.7, 0.0]))


@pytest.mark.parametrize("support", SUPPORTS)
def test_support_switch_keeps_the_world_the_same(measured, support):
    here, there = measured.pinned(support), measured.pinned(support.other)
    for spacing in (0.22, 0.34, 0.58):
        q = here.inverse_kinematics(np.array([spacing, 0.0]))
        x = np.concatenate([q, [0.0, 0.0]])
        switched, new_support = switch_support(x, support)
        assert new_support is support.other
        # The hook that becomes the support is on the bar before; it is the origin after.
        np.testing.assert_allclose(
            here.frame_position(here.swing_hook, q), [spacing, 0.0], atol=1e-9
        )
        np.testing.assert_allclose(
            there.frame_position(there.support.value, switched[:2]), 0.0, atol=1e-12
        )
        # The old support hook is now the swing hook, on the bar behind.
        np.testing.assert_allclose(
            there.frame_position(there.swing_hook, switched[:2]), [-spacing, 0.0], atol=1e-9
        )
        # Both hooks on bars at the same height, at rest: the same energy in either model.
        assert there.total_energy(switched) == pytest.approx(here.total_energy(x), abs=1e-9)


def test_support_switch_maps_every_point_and_velocity(measured):
    """Away from the bars too: points and their velocities relative to the new support agree."""
    h1, h2 = measured.pinned(Support.HOOK_1), measured.pinned(Support.HOOK_2)
    for x in random_states(30, seed=6):
        switched, _ = switch_support(x, Support.HOOK_1)
        pivot = h1.frame_position("hook_2", x[:2])
        pivot_velocity = h1.frame_velocity("hook_2", x[:2], x[2:])
        for frame in ("hook_1", "imu"):
            np.testing.assert_allclose(
                h2.frame_position(frame, switched[:2]),
                h1.frame_position(frame, x[:2]) - pivot,
                atol=1e-12,
            )
            np.testing.assert_allclose(
                h2.frame_velocity(frame, switched[:2], switched[2:]),
                h1.frame_velocity(frame, x[:2], x[2:]) - pivot_velocity,
                atol=1e-12,
            )
        mass_g = measured.total_mass_kg * G
        assert h2.potential_energy(switched[:2]) + mass_g * pivot[1] == pytest.approx(
            h1.potential_energy(x[:2]), abs=1e-9
        )


def test_switching_twice_is_the_identity():
    for x in random_states(50, seed=7):
        x[0] = wrap_angle(x[0])
        once, support = switch_support(x, Support.HOOK_1)
        twice, back = switch_support(once, support)
        assert back is Support.HOOK_1
        np.testing.assert_allclose(twice, x, atol=1e-12)


def test_the_asymmetric_robot_swings_differently_from_each_hook(measured):
    x = np.array([0.4, -1.2, 0.5, 1.0])
    difference = measured.f(x, 0.0, Support.HOOK_1) - measured.f(x, 0.0, Support.HOOK_2)
    assert np.linalg.norm(difference[2:]) > 1.0  # rad/s^2: the heavy motor arm matters


def test_motor_sign_convention():
    assert motor_sign(Support.HOOK_1) == 1.0
    assert motor_sign(Support.HOOK_2) == -1.0


def test_missing_urdf_is_a_usage_error(tmp_path):
    with pytest.raises(UsageError, match="no such URDF file"):
        RobotModel(tmp_path / "nope.urdf")


def test_malformed_urdf_names_the_line(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="x">\n  <link name="bar">\n</robot>\n')
    with pytest.raises(UsageError, match=r"bad\.urdf:3: not well-formed XML"):
        RobotModel(bad)


def test_urdf_without_an_elbow_is_refused(tmp_path):
    text = symmetric_urdf().read_text().replace('name="elbow"', 'name="knee"')
    other = tmp_path / "knee.urdf"
    other.write_text(text)
    with pytest.raises(UsageError, match="no revolute joint 'elbow'"):
        RobotModel(other)
