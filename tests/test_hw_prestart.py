"""The pre-start rest check on its own: a window of samples against a noise-derived bound."""

from __future__ import annotations

import math

import numpy as np
import pytest

from acromonk_bt.hw.safety import (
    SafetyStop,
    check_at_rest,
    rest_bound_rad_s,
    rest_window_needed_s,
)

LIMIT = 0.05  # the authors' rest condition, rad/s
GYRO_NOISE, ELBOW_NOISE = 0.03, 0.05  # the EKF's figures, rad/s
RATE_HZ = 300.0
N = 60  # 0.2 s at 300 Hz


def _check(gyro: np.ndarray, elbow: np.ndarray) -> None:
    check_at_rest(gyro, elbow, LIMIT, GYRO_NOISE, ELBOW_NOISE, N / RATE_HZ)


def test_a_robot_at_rest_passes_through_its_sensor_noise():
    """2000 windows of pure noise as large as the limit itself: none is refused (at 5.5
    standard deviations of the mean square the chi-square tail is ~1e-6 per window), though
    about a third of the single elbow samples exceed the limit."""
    rng = np.random.default_rng(0)
    singles_over = 0
    for _ in range(2000):
        elbow = rng.normal(0.0, ELBOW_NOISE, N)
        _check(rng.normal(0.0, GYRO_NOISE, (N, 3)), elbow)
        singles_over += int(abs(elbow[0]) >= LIMIT)
    assert singles_over > 500  # what the old one-sample check refused


def test_a_robot_drifting_above_the_limit_is_refused():
    rng = np.random.default_rng(1)
    drifting = 0.1 + rng.normal(0.0, ELBOW_NOISE, N)  # twice the limit, steadily
    with pytest.raises(SafetyStop, match=r"pre-start check: elbow rate 0\.1\d* rad/s RMS"):
        _check(rng.normal(0.0, GYRO_NOISE, (N, 3)), drifting)


def test_a_swing_through_its_turning_point_is_refused_though_its_mean_rate_is_zero():
    """A 0.1 rad swing of a 1.4 s pendulum, the window centred on its turning point: the
    mean rate over the window is zero, the RMS is not."""
    t = (np.arange(N) - (N - 1) / 2) / RATE_HZ
    omega = 2.0 * math.pi / 1.4
    rate = -0.1 * omega * np.sin(omega * t)  # zero at the window's centre
    gyro = np.zeros((N, 3))
    gyro[:, 0] = rate
    assert abs(np.mean(rate)) < 1e-12
    with pytest.raises(SafetyStop, match=r"pre-start check: IMU rate"):
        _check(gyro, np.zeros(N))


def test_the_bound_is_the_limit_seen_through_the_noise():
    assert rest_bound_rad_s(LIMIT, 0.0) == LIMIT
    assert rest_bound_rad_s(LIMIT, ELBOW_NOISE) == pytest.approx(math.sqrt(2.0) * LIMIT)


def test_the_window_needed_grows_with_the_noise():
    period_s = 1.0 / RATE_HZ
    assert rest_window_needed_s(LIMIT, 0.0, period_s) == period_s  # ideal sensors: one sample
    # noise as large as the limit: 2 (4 * 1)^2 = 32 samples
    assert rest_window_needed_s(LIMIT, LIMIT, period_s) == pytest.approx(32 * period_s)
    assert rest_window_needed_s(LIMIT, 2 * LIMIT, period_s) == pytest.approx(512 * period_s)
