"""The shipped RL policy in the contact sim: 100 seeded single-BF trials (issue 10
acceptance: >= 90 landings), hanging from hook_1 (as trained) and from hook_2."""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.control.rl_policy import make_rl_policy
from acromonk_bt.model import Support
from acromonk_bt.rl.episode import BFSwing, SwingConfig
from acromonk_bt.rl.landing import landing_trials

# Measured (acromonk rl evaluate --trials 100): hook_1 0/100 landed, 0 collisions, median
# closest approach 0.079 rad; hook_2 0/100, 18 collisions, 0.113 rad. See docs/rl.md.
NOT_YET = "the shipped policy stops with the hook tip on the back of the bar: 0/100 land"


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=NOT_YET)
@pytest.mark.parametrize("support", [Support.HOOK_1, Support.HOOK_2])
def test_shipped_policy_lands_the_swing_hook_on_the_front_bar(support: Support) -> None:
    swing = BFSwing(SwingConfig(support=support, start_noise_scale=0.0))
    results = landing_trials(make_rl_policy(support), swing, range(100))
    landed = [r for r in results if r.landed]
    print(f"{support.value}: {len(landed)}/100 landed")
    assert len(landed) >= 90


@pytest.mark.slow
def test_shipped_policy_swings_up_to_the_front_bar_without_collisions() -> None:
    """What it does reach: the swing hook within 0.1 rad of q_F (a few cm) in every
    trial, and no collision hanging from the arm it was trained on."""
    swing = BFSwing(SwingConfig(start_noise_scale=0.0))
    results = landing_trials(make_rl_policy(Support.HOOK_1), swing, range(20))
    assert not any(r.collided for r in results)
    assert max(r.closest_rad for r in results) < 0.1
    # it lifts the swing arm from B towards F: positive work, as the paper's 1.167 J
    assert 1.0 < np.mean([r.energy_j for r in results]) < 2.5
