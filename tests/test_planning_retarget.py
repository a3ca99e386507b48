"""--ladder-spacing: boundary states at a bar move with it (hook-point IK, as in the paper)."""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.errors import UsageError
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.config import BEHAVIORS, default_config_path, load_config
from acromonk_bt.planning.retarget import for_ladder_spacing


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel()


@pytest.mark.parametrize("support", list(Support))
@pytest.mark.parametrize("behavior", BEHAVIORS)
def test_same_spacing_keeps_the_states(behavior: str, support: Support, robot):
    config = load_config(default_config_path(behavior))
    moved = for_ladder_spacing(config, config.ladder_spacing_m, robot.pinned(support))
    np.testing.assert_allclose(moved.x0, config.x0, atol=1e-9)
    np.testing.assert_allclose(moved.xf, config.xf, atol=1e-9)


@pytest.mark.parametrize("support", list(Support))
@pytest.mark.parametrize("behavior", BEHAVIORS)
def test_hook_follows_its_bar(behavior: str, support: Support, robot):
    pinned = robot.pinned(support)
    config = load_config(default_config_path(behavior))
    moved = for_ladder_spacing(config, 0.38, pinned)
    assert moved.ladder_spacing_m == 0.38
    hook = pinned.swing_hook
    for key, letter in (("x0", behavior[0]), ("xf", behavior[1])):
        old, new = np.asarray(getattr(config, key)), np.asarray(getattr(moved, key))
        if letter == "Z":
            np.testing.assert_array_equal(new, old)
            continue
        shift = np.array([0.04 if letter == "F" else -0.04, 0.0])
        np.testing.assert_allclose(
            pinned.frame_position(hook, new[:2]), pinned.frame_position(hook, old[:2]) + shift,
            atol=1e-9,
        )  # fmt: skip
        np.testing.assert_allclose(
            pinned.frame_velocity(hook, new[:2], new[2:]),
            pinned.frame_velocity(hook, old[:2], old[2:]),
            atol=1e-9,
        )


def test_unreachable_spacing_names_the_option(robot):
    config = load_config(default_config_path("BF"))
    with pytest.raises(UsageError, match=r"--ladder-spacing 0\.9: .*spans at most"):
        for_ladder_spacing(config, 0.9, robot.pinned(Support.HOOK_1))
    with pytest.raises(UsageError, match=r"--ladder-spacing -0\.1"):
        for_ladder_spacing(config, -0.1, robot.pinned(Support.HOOK_1))
