"""rl audit: each reward variant's return, computed from one Table III rollout, equals the
return of the env configured with that variant on the same seeded episode (needs gymnasium)."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("gymnasium", reason="the env needs the [rl] extra (make rl)")

from acromonk_bt.rl.audit import (
    VARIANTS,
    Constant,
    EpisodeRecord,
    landing_work_slope,
    record_episode,
)
from acromonk_bt.rl.env import AcroMonkBFEnv, BFEnvConfig
from acromonk_bt.rl.landing import plan_tracker
from acromonk_bt.rl.reward import RewardConfig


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
    """TVLQR lands its plan's swing in 1.9 s: the recipe's return (landing pay-off,
    potential shaping, energy charge) computed from the paper's rollout is the env's."""
    env = AcroMonkBFEnv(BFEnvConfig(episode_s=5.0, landing_reward=1.0))
    tvlqr, plan = plan_tracker("tvlqr", env.swing)
    record = record_episode(tvlqr, plan, env, seed=4)
    assert record.landed and record.reached and not record.collided
    # the 1.874 s one-pump plan, q_F just after its end; |work| 2.96 J (seed 4), above the
    # signed work of Table IV (TVLQR 1.52 J per landing on the trials): the elbow
    # also brakes on the way
    assert plan.duration_s - 0.2 < record.swing_s < plan.duration_s + 0.3
    assert 2.5 < record.abs_work_j < 4.5
    recipe = VARIANTS["+ distance potential 30/m"]  # every change at once
    total, info = _env_return(AcroMonkBFEnv(_env_config(recipe)), tvlqr, plan, seed=4)
    assert info["landed"]
    assert record.variant_return(recipe) == pytest.approx(total, rel=1e-9)
    paper, _ = _env_return(AcroMonkBFEnv(BFEnvConfig(episode_s=5.0)), tvlqr, plan, seed=4)
    assert record.variant_return(VARIANTS["table3"]) == pytest.approx(paper, rel=1e-9)


def test_a_collision_is_charged_the_ticks_it_saves() -> None:
    """Pushing the hook back into the back bar ends the episode at once: Table III charges
    it 20 (less than 2 s of doing nothing), the recipe the ticks left as well."""
    env = AcroMonkBFEnv(BFEnvConfig(landing_reward=1.0))
    record = record_episode(Constant(-3.0), None, env, seed=1)
    assert record.collided and record.swing_s < 0.1
    recipe = VARIANTS["+ collision 1/tick left"]
    total, info = _env_return(AcroMonkBFEnv(_env_config(recipe, 2.0)), Constant(-3.0), None, 1)
    assert info["collision"] and record.variant_return(recipe) == pytest.approx(total)
    assert total < -20.0 - 0.9 * 500  # at least 450 of the 500 ticks were left


def _env_config(variant, episode_s: float = 5.0) -> BFEnvConfig:
    return BFEnvConfig(
        episode_s=episode_s,
        landing_reward=variant.landing_reward,
        shaping="potential",
        potential_scale=variant.potential_scale,
        energy_weight_per_j=variant.energy_weight_per_j,
        collision_per_tick_left=variant.collision_per_tick_left,
        distance_potential_per_m=variant.distance_potential_per_m,
        landing_needs_seated_support=variant.landing_needs_seated_support,
        reward=RewardConfig(elbow_vel_penalty_cap=variant.elbow_vel_penalty_cap),
    )


def _landing(**changes) -> EpisodeRecord:
    """A landing's record (reached, the hook seated, 150 ticks left), with ``changes``."""
    fields = dict(
        terms={"r_tar": 30.0, "r_vel": -2.0, "r_tb_above": 40.0, "r_tc": 20.0},
        r_vel_ticks=np.array([-2.0]),
        potential_start=0.1,
        potential_end=3.2,
        distance_start_m=0.68,
        distance_end_m=0.0,
        abs_work_j=2.0,
        ticks_left=150,
        reached=True,
        landed=True,
        support_seated=True,
        collided=False,
        swing_s=1.9,
    )
    return EpisodeRecord(**{**fields, **changes})


def test_among_landings_the_fine_tune_reward_pays_less_work_more() -> None:
    """Two landings alike but for their elbow work: the recipe charges each J its weight,
    so the return's slope against the work is minus that weight."""
    records = [_landing(abs_work_j=w, swing_s=4.4) for w in (2.5, 3.5)]
    fine_tune = VARIANTS["fine-tune: energy 30/J"]
    assert landing_work_slope(records, fine_tune) == pytest.approx(-30.0)
    assert landing_work_slope(records, VARIANTS["table3"]) == pytest.approx(0.0, abs=1e-9)
    assert np.isnan(landing_work_slope(records[:1], fine_tune))


def test_the_seated_gate_takes_the_pay_off_from_a_landing_that_unseats_the_support() -> None:
    """The same landing, the support hook seated after it or not: the gated variant pays
    the 300 only to the first; the ungated one pays both alike."""
    seated, unseated = (_landing(support_seated=s) for s in (True, False))
    gated = VARIANTS["+ landing only with the support seated"]
    ungated = VARIANTS["fine-tune: energy 30/J"]
    assert seated.variant_return(gated) - unseated.variant_return(gated) == pytest.approx(300.0)
    assert seated.variant_return(ungated) == pytest.approx(unseated.variant_return(ungated))
    assert seated.variant_return(gated) == pytest.approx(seated.variant_return(ungated))
