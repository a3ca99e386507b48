"""The IMU pass-through estimator against Pinocchio's kinematics of the same motion."""

from __future__ import annotations

import math

import numpy as np
import pytest
from runner_support import sensor_frame

from acromonk_bt.backend import SensorFrame
from acromonk_bt.estimation import ImuPassThrough
from acromonk_bt.model import RobotModel, Support, switch_support, wrap_angle


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel()


def _close(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    d = np.asarray(a) - np.asarray(b)
    d[:2] = [wrap_angle(v) for v in d[:2]]
    return bool(np.all(np.abs(d) < tol))


@pytest.mark.parametrize("support", list(Support))
@pytest.mark.parametrize("yaw_rad", [0.0, 1.1, -2.7])
def test_state_from_imu_and_encoder_matches_the_true_state(model, support, yaw_rad):
    rng = np.random.default_rng(7)
    estimator = ImuPassThrough(model)
    for _ in range(50):
        x = np.concatenate([rng.uniform(-math.pi, math.pi, 2), rng.uniform(-8.0, 8.0, 2)])
        x_hat = estimator.update(sensor_frame(model, support, x, 0.0, yaw_rad), support, 0.0)
        assert _close(x_hat, x, 1e-9), (x, x_hat)


def test_estimates_for_both_supports_are_related_by_the_support_switch(model):
    """One physical pose, read as hanging from hook_1 or hook_2: the switch map links them."""
    estimator = ImuPassThrough(model)
    x1 = np.array([0.4, 1.3, -1.2, 2.5])
    frame = sensor_frame(model, Support.HOOK_1, x1, 0.0, 0.5)
    x2_expected, _ = switch_support(x1, Support.HOOK_1)
    assert _close(estimator.update(frame, Support.HOOK_2, 0.0), x2_expected, 1e-9)


def test_invalid_frame_repeats_the_last_estimate(model):
    estimator = ImuPassThrough(model)
    x = np.array([0.2, -0.5, 0.1, 0.3])
    good = sensor_frame(model, Support.HOOK_1, x, 0.0)
    first = estimator.reset(good, Support.HOOK_1)
    bad = SensorFrame(
        time_s=0.01, elbow_pos_rad=math.nan, elbow_vel_rad_s=0.0, elbow_torque_nm=0.0, valid=False
    )
    assert np.array_equal(estimator.update(bad, Support.HOOK_1, 0.0), first)


def test_estimator_never_reads_ground_truth_it_uses_only_the_frame(model):
    """Same frame, same estimate, whatever happened before (no hidden state besides the
    last good estimate)."""
    estimator = ImuPassThrough(model)
    frame = sensor_frame(model, Support.HOOK_2, np.array([-0.3, 0.7, 0.5, -1.0]), 0.0, 2.0)
    a = estimator.update(frame, Support.HOOK_2, 1.0)
    estimator.update(sensor_frame(model, Support.HOOK_2, np.ones(4), 0.0), Support.HOOK_2, 0.0)
    assert np.array_equal(estimator.update(frame, Support.HOOK_2, -3.0), a)
