"""The BF swing set-up shared by the env and the landing trials (numpy only)."""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.model import Support
from acromonk_bt.rl.episode import BFSwing, SwingConfig


@pytest.fixture(scope="module")
def swing() -> BFSwing:
    return BFSwing(SwingConfig(start_noise_scale=0.0))


def test_the_simulated_release_frees_the_back_hook_and_keeps_the_support(swing) -> None:
    x = swing.start(np.random.default_rng(0))
    gt = swing.backend.ground_truth()
    assert gt.seated_bar[Support.HOOK_1] == 2 and gt.seated_bar[Support.HOOK_2] is None
    assert x[3] > 1.45  # the switch condition, measured on the (noisy) encoder
    assert not swing.collided() and not swing.support_lost() and not swing.landed()
    # the swing hook sits just in front of and above the back bar (m, support bar frame)
    p = swing.swing_groove(x[:2])
    assert np.hypot(*(p - swing.geometry.p_back_m)) < 0.03


def test_pushing_the_swing_hook_down_onto_the_back_bar_collides(swing) -> None:
    swing.start(np.random.default_rng(0))
    hits = 0
    for _ in range(10):
        swing.step(-3.0)
        hits += swing.collided()
    assert hits > 0 and not swing.support_lost()


def test_arrival_starts_put_the_swing_groove_above_the_target_bar() -> None:
    swing = BFSwing(SwingConfig(arrival_start_probability=1.0))
    (y_lo, y_hi), (z_lo, z_hi) = swing.config.arrival_offset_m
    for seed in range(5):
        x = swing.start(np.random.default_rng(seed))
        dy, dz = swing.swing_groove(x[:2]) - swing.geometry.p_front_m
        assert y_lo - 1e-6 <= dy <= y_hi + 1e-6 and z_lo - 1e-6 <= dz <= z_hi + 1e-6
        vy, vz = swing.pinned.frame_velocity(Support.HOOK_2.value, x[:2], x[2:])
        assert vy >= -1e-6 and vz <= 1e-6  # forward and down
        assert not swing.collided()


def test_mission_starts_release_right_after_the_other_arms_landing() -> None:
    """forward_5x flies BR right after each catch: the other arm's BF (TVLQR) lands on the
    support bar, the catch pushes its hook in, BR follows at once. The robot is then still
    swinging, so its release state differs from the one from rest in B."""
    mission = BFSwing(SwingConfig(mission_start_probability=1.0, start_noise_scale=0.0))
    rest = BFSwing(SwingConfig(start_noise_scale=0.0))
    x_rest = rest.start(np.random.default_rng(0))
    x = mission.start(np.random.default_rng(0))
    # before the release: the settle, BR and TVLQR's 1.88 s BF with its hold, the catch
    assert mission.time_s > rest.time_s + 1.9
    gt = mission.backend.ground_truth()
    assert gt.seated_bar[Support.HOOK_1] == 2 and gt.seated_bar[Support.HOOK_2] is None
    assert x[3] > 1.45 and not mission.collided()
    assert np.hypot(*(mission.swing_groove(x[:2]) - mission.geometry.p_back_m)) < 0.03
    # the shoulder's rate at the switch: not the release from rest (measured -1.05 rad/s from
    # rest, -0.24 after the landing, seed 0, no start noise)
    assert abs(x[2] - x_rest[2]) > 0.3
