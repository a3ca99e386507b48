"""``AcroMonkBF-v0``: Gymnasium's checks, seeding, and how episodes end (needs the [rl] extra)."""

from __future__ import annotations

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from gymnasium.utils.env_checker import check_env  # noqa: E402

from acromonk_bt.rl.env import ENV_ID, AcroMonkBFEnv, BFEnvConfig, register  # noqa: E402
from acromonk_bt.rl.reward import reward_terms  # noqa: E402


@pytest.fixture(scope="module")
def env() -> AcroMonkBFEnv:
    return AcroMonkBFEnv()


def test_passes_gymnasiums_env_checker() -> None:
    register()
    check_env(gymnasium.make(ENV_ID).unwrapped, skip_render_check=True)


def test_reset_is_deterministic_per_seed_and_starts_after_the_release(env) -> None:
    obs_a, info_a = env.reset(seed=3)
    obs_b, info_b = env.reset(seed=3)
    _, info_c = env.reset(seed=4)
    np.testing.assert_array_equal(obs_a, obs_b)
    np.testing.assert_array_equal(info_a["x"], info_b["x"])
    assert not np.array_equal(info_a["x"], info_c["x"])
    # the simulated BR leaves x = (-0.524, -1.964, -0.333, 1.453), then sigma_BR0 noise:
    # support arm turned back, elbow folded and opening (paper Sec. III-B)
    x = info_a["x"]
    assert -0.7 < x[0] < -0.4 and -2.15 < x[1] < -1.75
    assert x[2] < 0.2 and x[3] > 0.8
    assert not env.swing.collided() and not env.swing.support_lost()
    assert obs_a.dtype == np.float32 and np.all(np.abs(obs_a - x) < 0.15)  # sigma 0.025 noise


def test_pushing_the_swing_hook_back_onto_its_bar_is_a_collision(env) -> None:
    env.reset(seed=0)
    for _step in range(1, 30):
        _, reward, terminated, truncated, info = env.step(np.array([-1.0], np.float32))
        if terminated:
            break
    assert terminated and not truncated and info["collision"] and not info["is_success"]
    assert info["terms"]["r_c"] == -20.0
    assert reward == pytest.approx(sum(info["terms"].values()))


def test_a_passive_swing_is_truncated_after_2_s_with_the_rewards_of_its_states(env) -> None:
    env.reset(seed=1)
    steps = 0
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(1, np.float32))
        steps += 1
        x = info["x"]
        p = env.swing.swing_groove(x[:2])
        terms = reward_terms(p, x[:2], x[3], 0.0, 0.0, info["collision"], env.swing.geometry)
        assert info["terms"] == pytest.approx(terms)
        if terminated or truncated:
            break
    assert truncated and not terminated and steps == 500  # 2 s at 250 Hz
    assert not info["is_success"]


@pytest.mark.parametrize("end_at_target", [True, False])
def test_at_the_front_bar_r_tar_pays_and_the_paper_ends_the_episode(end_at_target: bool) -> None:
    from acromonk_bt.backend import FixedPoint, InitialCondition

    env = AcroMonkBFEnv(BFEnvConfig(end_at_target=end_at_target))
    env.reset(seed=0)
    # put the robot at F: both hooks seated, support on bar 2, swing hook on bar 3
    env.swing.backend.reset(InitialCondition(fixed_point=FixedPoint.F, support_bar=2))
    for _ in range(5):
        _, reward, terminated, truncated, info = env.step(np.zeros(1, np.float32))
        assert info["reached"] and info["terms"]["r_tar"] == 30.0 and not info["collision"]
        assert reward > 30.0  # plus r_tb+ (the groove is on the bar) and r_tc
        assert terminated is end_at_target and not truncated
        if terminated:
            assert info["is_success"]
            break


def test_the_landing_reward_flies_the_catch_at_q_f_and_pays_a_seated_hook() -> None:
    """Not in the paper: at F (the hook seated) the catch keeps it seated, so it pays; the
    reached-but-unseated case is the catch's own outcome, checked in the ground truth."""
    from acromonk_bt.backend import FixedPoint, InitialCondition

    env = AcroMonkBFEnv(BFEnvConfig(landing_reward=25.0))
    env.reset(seed=0)
    env.swing.backend.reset(InitialCondition(fixed_point=FixedPoint.F, support_bar=2))
    t0_s = env.swing.time_s
    _, reward, terminated, _, info = env.step(np.zeros(1, np.float32))
    assert terminated and info["reached"] and info["landed"]
    assert info["terms"]["r_landed"] == 25.0 and reward > 55.0  # + r_tar 30 + r_tb+ ...
    # the step ran the paper's catch and the rest after it: 0.1 + 0.1 + 0.3 s
    assert env.swing.time_s - t0_s == pytest.approx(0.004 + 0.5, abs=0.005)
    assert env.swing.landed()
    plain = AcroMonkBFEnv(BFEnvConfig())
    plain.reset(seed=0)
    plain.swing.backend.reset(InitialCondition(fixed_point=FixedPoint.F, support_bar=2))
    _, _, _, _, info = plain.step(np.zeros(1, np.float32))
    assert "r_landed" not in info["terms"] and "landed" not in info


@pytest.mark.parametrize("support_seated", [True, False])
def test_the_landing_can_be_paid_only_with_the_support_hook_still_seated(
    support_seated: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Not in the paper: a landing that pulls the old support hook out of its groove is not
    the mission's success (its next back release flings the elbow), so with the gate on it
    pays nothing; the seat test is the scene's (at F the support hook is seated: pays)."""
    from acromonk_bt.backend import FixedPoint, InitialCondition

    env = AcroMonkBFEnv(BFEnvConfig(landing_reward=25.0, landing_needs_seated_support=True))
    env.reset(seed=0)
    env.swing.backend.reset(InitialCondition(fixed_point=FixedPoint.F, support_bar=2))
    if not support_seated:  # as if the catch had pulled the support hook beside its groove
        monkeypatch.setattr(env.swing, "support_seated", lambda: False)
    _, _, terminated, _, info = env.step(np.zeros(1, np.float32))
    assert terminated and info["landed"] and info["support_seated"] is support_seated
    assert info["terms"]["r_landed"] == (25.0 if support_seated else 0.0)


def test_action_repeat_holds_the_torque_and_sums_the_ticks_rewards() -> None:
    """3 ticks per decision (~83 Hz, about the robot's 80 Hz policy): the same swing as
    three 250 Hz steps at that torque, and the episode still ends after 2 s of ticks."""
    held = AcroMonkBFEnv(BFEnvConfig(action_repeat=3))
    ticks = AcroMonkBFEnv(BFEnvConfig())
    held.reset(seed=5)
    ticks.reset(seed=5)
    action = np.array([0.3], np.float32)
    t0_s = held.swing.time_s
    _, reward, _, _, info = held.step(action)
    assert held.swing.time_s - t0_s == pytest.approx(3 / 250.0)
    total, work_j = 0.0, 0.0
    for _ in range(3):
        _, r, _, _, tick_info = ticks.step(action)
        total, work_j = total + r, work_j + tick_info["elbow_work_j"]
    np.testing.assert_allclose(info["x"], tick_info["x"], atol=1e-12)
    assert reward == pytest.approx(total)
    assert info["elbow_work_j"] == pytest.approx(work_j)
    steps = 1
    while True:
        _, _, terminated, truncated, _ = held.step(np.zeros(1, np.float32))
        steps += 1
        if terminated or truncated:
            break
    if truncated:
        assert steps == 167  # ceil(500 ticks / 3)


def test_potential_shaping_pays_the_change_of_table3s_state_rewards() -> None:
    """Over an episode the shaped r_tb+ and r_tc add up to their (scaled) value at the end
    minus at the start; the energy term charges |u dq2| per J (both not in the paper)."""
    config = BFEnvConfig(
        shaping="potential", energy_weight_per_j=2.0, distance_potential_per_m=30.0
    )
    env = AcroMonkBFEnv(config)
    _, info = env.reset(seed=2)
    start = env.potential_terms(info["x"])
    assert set(start) == {"r_tb_above", "r_tc", "r_distance"}
    shaped = dict.fromkeys(start, 0.0)
    for _ in range(200):
        _, _, terminated, truncated, info = env.step(np.array([0.5], np.float32))
        for key in shaped:
            shaped[key] += info["terms"][key]
        assert info["terms"]["r_energy"] == pytest.approx(-2.0 * abs(info["elbow_work_j"]))
        if terminated or truncated:
            break
    end = env.potential_terms(info["x"])
    for key in shaped:
        assert shaped[key] == pytest.approx(end[key] - start[key], abs=1e-9)


def test_the_start_curriculum_knob_switches_starts_to_arrivals_above_the_target_bar() -> None:
    env = AcroMonkBFEnv()
    env.set_arrival_start_probability(1.0)
    _, info = env.reset(seed=0)
    groove = env.swing.swing_groove(info["x"][:2])
    assert np.linalg.norm(groove - env.swing.geometry.p_front_m) < 0.08  # by the front bar
    env.set_arrival_start_probability(0.0)
    _, info = env.reset(seed=0)
    assert -0.7 < info["x"][0] < -0.4  # the release again


@pytest.mark.parametrize(
    "bad",
    [
        {"shaping": "dense"},
        {"action_repeat": 0},
        {"energy_weight_per_j": -1.0},
        {"distance_potential_per_m": 30.0},  # only as a potential
    ],
)
def test_bad_env_settings_are_usage_errors(bad: dict) -> None:
    from acromonk_bt.errors import UsageError

    with pytest.raises(UsageError):
        BFEnvConfig(**bad)


def _collided_contact_by_contact(swing) -> bool:
    """``BFSwing.collided`` as first written: one MuJoCo contact object at a time."""
    from acromonk_bt.rl.episode import GRAZE_DEPTH_M, LANDED_BELOW_M

    data = swing.backend.data
    groove_z = swing.backend.scene.groove_yz(data, swing.swing)[1]
    landing_allowed = groove_z > swing._target_bar_yz[1] - LANDED_BELOW_M
    for i in range(data.ncon):
        contact = data.contact[i]
        if contact.dist > 0.0:
            continue
        g1, g2 = int(contact.geom1), int(contact.geom2)
        mine, other = (g1, g2) if g1 in swing._robot else (g2, g1)
        if mine in swing._support_hook and other == swing._support_bar_geom:
            continue
        if landing_allowed and mine in swing._swing_hook and other == swing._target_bar_geom:
            continue
        grazing = contact.dist > -GRAZE_DEPTH_M
        if grazing and mine in swing._swing_hook and other == swing._back_bar_geom:
            continue
        return True
    return False


def test_each_ticks_reward_is_table3_recomputed_from_the_state_to_the_last_bit() -> None:
    """The env keeps the last tick's state and computes the per-state rewards once per tick
    (issue 18's speed-up); recomputing every term from the simulator's state after each tick,
    as the env did before, must give the same floats exactly, and the collision test the
    same answer as a contact-by-contact reading of MuJoCo's contacts."""
    from acromonk_bt.rl.reward import elbow_work_penalty, potential_differences

    config = BFEnvConfig(
        shaping="potential", energy_weight_per_j=30.0, distance_potential_per_m=30.0
    )
    env = AcroMonkBFEnv(config)
    rng = np.random.default_rng(5)
    collisions = 0
    for episode in range(3):
        _, info = env.reset(seed=10 + episode)
        x_before, u_prev = info["x"], 0.0
        previous = env.potential_terms(info["x"])
        for _ in range(500):
            action = float(np.clip(rng.normal(0.3, 0.5), -1.2, 1.2))  # some beyond the limit
            _, reward, terminated, truncated, info = env.step(np.array([action], np.float32))
            x = env.swing.state()
            np.testing.assert_array_equal(info["x"], x)
            u_requested = float(np.float32(action)) * 3.0
            u = min(max(u_requested, -3.0), 3.0)
            collided = _collided_contact_by_contact(env.swing) or env.swing.support_lost()
            assert info["collision"] == collided
            p = env.swing.swing_groove(x[:2])
            geometry = env.swing.geometry
            terms = reward_terms(p, x[:2], x[3], u_requested, u_prev, collided, geometry)
            now = env.potential_terms(x)
            terms = {**terms, **potential_differences(now, previous)}
            terms["r_energy"] = elbow_work_penalty(u, x[1] - x_before[1], 30.0)
            assert info["terms"] == terms  # the same keys, the same floats
            assert info["elbow_work_j"] == u * (x[1] - x_before[1])
            assert reward == float(sum(terms.values()))
            x_before, u_prev, previous = x, u_requested, now
            collisions += collided
            if terminated or truncated:
                break
    assert collisions > 0  # the random torques also hit a bar: the contact test was exercised
