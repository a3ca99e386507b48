"""rl audit: each reward variant's return, computed from one Table III rollout, equals the
return of the env configured with that variant on the same seeded episode (needs gymnasium)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("gymnasium", reason="the env needs the [rl] extra (make rl)")

from acromonk_bt.rl.audit import VARIANTS, Passive, audit, record_episode  # noqa: E402
from acromonk_bt.rl.env import AcroMonkBFEnv, BFEnvConfig  # noqa: E402
from acromonk_bt.rl.landing import plan_tracker  # noqa: E402


def _env_return(env: AcroMonkBFEnv, controller, plan, seed: int) -> tuple[float, dict]:
    obs, _ = env.reset(seed=seed)
    controller.reset(plan)
    t_s, total = 0.0, 0.0
    while True:
        u_nm = controller.torque(t_s, np.asarray(obs, dtype=float))
        obs, reward, terminated, truncated, info = env.step(np.array([u_nm / 3.0], np.float32))
        t_s, total = t_s + 1.0 / 250.0, total + reward
        if terminated or truncated:
            return total, info


def test_variant_returns_match_the_env_flown_with_that_variant() -> None:
    """TVLQR lands its plan's swing in 4.4 s: the recipe's return (landing pay-off,
    potential shaping, energy charge) computed from the paper's rollout is the env's."""
    env = AcroMonkBFEnv(BFEnvConfig(episode_s=5.0, landing_reward=1.0))
    tvlqr, plan = plan_tracker("tvlqr", env.swing)
    record = record_episode(tvlqr, plan, env, seed=4)
    assert record.landed and record.reached and not record.collided
    assert 4.0 < record.swing_s < 4.8 and 2.5 < record.abs_work_j < 5.0
    landing, scale, energy = VARIANTS["+ energy 1/J"]
    variant = BFEnvConfig(
        episode_s=5.0,
        landing_reward=landing,
        shaping="potential",
        potential_scale=scale,
        energy_weight_per_j=energy,
    )
    total, info = _env_return(AcroMonkBFEnv(variant), tvlqr, plan, seed=4)
    assert info["landed"]
    assert record.variant_return(landing, scale, energy) == pytest.approx(total, rel=1e-9)
    paper, _ = _env_return(AcroMonkBFEnv(BFEnvConfig(episode_s=5.0)), tvlqr, plan, seed=4)
    assert record.variant_return(*VARIANTS["table3"]) == pytest.approx(paper, rel=1e-9)


def test_no_torque_never_lands_and_pays_nothing_for_work() -> None:
    records = audit({"passive": (Passive(), None)}, range(2), episode_s=1.0)["passive"]
    assert not any(r.landed or r.reached for r in records)
    assert all(r.abs_work_j == 0.0 and r.swing_s == pytest.approx(1.0) for r in records)
