"""Table III's reward terms against values worked out by hand (numpy only: no extra needed)."""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.rl.reward import (
    POTENTIAL_TERMS,
    BFGeometry,
    RewardConfig,
    elbow_work_penalty,
    g,
    h,
    potential_differences,
    reward_terms,
    state_rewards,
)

Q_F = np.array([0.6, 2.0])
GEOMETRY = BFGeometry(
    p_back_m=np.array([-0.34, 0.0]), p_front_m=np.array([0.34, 0.0]), q_target_rad=Q_F
)
FRONT = GEOMETRY.p_front_m


def _terms(p, q=(0.0, 0.0), dq2=0.0, u=0.0, u_prev=0.0, collided=False) -> dict[str, float]:
    return reward_terms(np.asarray(p), np.asarray(q), dq2, u, u_prev, collided, GEOMETRY)


def test_g_is_one_at_the_bar_and_zero_from_d_max_on() -> None:
    assert g([0.0, 0.0], [0.0, 0.0], 0.1) == pytest.approx(1.0)
    assert g([0.05, 0.0], [0.0, 0.0], 0.1) == pytest.approx(0.25)
    assert g([0.0, 0.1], [0.0, 0.0], 0.1) == 0.0
    assert g([0.3, 0.0], [0.0, 0.0], 0.1) == 0.0


def test_h_counts_only_the_side_the_normal_points_to() -> None:
    assert h([0.03, -0.04], [0.0, 0.0], 0.15, (1.7, -1.0)) == pytest.approx(4.0 / 9.0)
    assert h([-0.03, 0.04], [0.0, 0.0], 0.15, (1.7, -1.0)) == 0.0


def test_back_bar_term_is_a_penalty() -> None:
    # 5 cm in front of the back bar, d_max = 10 r_bar = 0.1 m: -(0.5 - 1)^2
    terms = _terms(GEOMETRY.p_back_m + np.array([0.05, 0.0]))
    assert terms["r_sb"] == pytest.approx(-0.25)
    assert terms["r_cb"] == terms["r_tb_below"] == terms["r_tb_above"] == 0.0


def test_support_bar_term_is_a_penalty() -> None:
    # 8.5 cm below the support bar, d_max = 17 r_bar = 0.17 m
    assert _terms([0.0, -0.085])["r_cb"] == pytest.approx(-0.25)


def test_target_bar_from_above_sums_three_ranges() -> None:
    # behind and above the target bar, 5 cm away: d_max = 0.3, 0.15, 0.1 m
    terms = _terms(FRONT + np.array([-0.03, 0.04]))
    assert terms["r_tb_above"] == pytest.approx(25 / 36 + 4 / 9 + 1 / 4)
    assert terms["r_tb_below"] == 0.0


def test_target_bar_from_below_is_penalised() -> None:
    terms = _terms(FRONT + np.array([0.03, -0.04]))
    assert terms["r_tb_below"] == pytest.approx(-5 * 4 / 9)
    assert terms["r_tb_above"] == 0.0


def test_reaching_q_f_within_delta_q_pays_30() -> None:
    near = _terms([0.0, -0.6], q=Q_F + np.array([0.03, 0.03]))  # 0.042 rad off
    assert near["r_tar"] == 30.0
    assert near["r_tc"] == pytest.approx(0.2 * np.exp(-0.5 * 0.0018))
    far = _terms([0.0, -0.6], q=Q_F + np.array([0.04, 0.04]))  # 0.057 rad off
    assert far["r_tar"] == 0.0
    one_rad_off = _terms([0.0, -0.6], q=Q_F + np.array([1.0, 1.0]))
    assert one_rad_off["r_tc"] == pytest.approx(0.2 * np.exp(-1.0))


def test_dynamic_penalties_and_collision() -> None:
    terms = _terms([0.0, -0.6], dq2=-7.0, u=3.5, u_prev=1.5, collided=True)
    assert terms["r_u"] == pytest.approx(-0.25)
    assert terms["r_vel"] == pytest.approx(-1.0)
    assert terms["r_udot"] == pytest.approx(-0.002)
    assert terms["r_c"] == -20.0
    calm = _terms([0.0, -0.6], dq2=5.9, u=-3.0, u_prev=-3.0)
    assert calm["r_u"] == calm["r_vel"] == calm["r_udot"] == calm["r_c"] == 0.0


def test_geometry_puts_the_swing_groove_on_the_target_bar() -> None:
    pinned = RobotModel().pinned(Support.HOOK_1)
    geometry = BFGeometry.from_ladder(pinned, Ladder.uniform(6, 0.34), 2)
    np.testing.assert_allclose(geometry.p_front_m, [0.34, 0.0])
    np.testing.assert_allclose(geometry.p_back_m, [-0.34, 0.0])
    groove = pinned.frame_position(Support.HOOK_2.value, geometry.q_target_rad)
    np.testing.assert_allclose(groove, [0.34, 0.0], atol=1e-6)
    assert geometry.q_target_rad[0] > 0.0 and geometry.q_target_rad[1] > 0.0


def test_potential_differences_pay_the_change_so_a_path_pays_its_ends_only() -> None:
    """Potential shaping (not in the paper): along any path the shaped r_tb+ and r_tc sum
    to their value at the end minus at the start, so parking by the bar pays nothing more
    than arriving there once; the other terms pass through unchanged."""
    path = [np.array([0.14 + k * 0.17 / 24, 0.0]) for k in range(25)]
    path += [path[-1]] * 50  # then it parks, the groove 3 cm behind the bar's centre
    q_path = [np.array([0.0, 0.08 * k]) for k in range(len(path))]
    previous = state_rewards(path[0], q_path[0], GEOMETRY)
    shaped_sum = dict.fromkeys(POTENTIAL_TERMS, 0.0)
    for p, q in zip(path[1:], q_path[1:], strict=True):
        terms = _terms(p, q)
        shaped = potential_differences(terms, previous)
        assert {k: v for k, v in shaped.items() if k not in POTENTIAL_TERMS} == {
            k: v for k, v in terms.items() if k not in POTENTIAL_TERMS
        }
        for key in POTENTIAL_TERMS:
            shaped_sum[key] += shaped[key]
        previous = state_rewards(p, q, GEOMETRY)
    end = state_rewards(path[-1], q_path[-1], GEOMETRY)
    start = state_rewards(path[0], q_path[0], GEOMETRY)
    for key in POTENTIAL_TERMS:
        assert shaped_sum[key] == pytest.approx(end[key] - start[key], abs=1e-12)
    # as printed, the 50 parked steps alone pay 50 times the parked state's r_tb+ (> 1 each)
    assert end["r_tb_above"] > 1.0


def test_state_rewards_are_table3s_per_state_terms() -> None:
    for p, q in (([0.33, 0.02], [0.6, 2.0]), ([0.0, -0.3], [0.0, 0.0])):
        terms = _terms(p, q)
        state = state_rewards(np.asarray(p), np.asarray(q), GEOMETRY)
        assert state == {key: terms[key] for key in POTENTIAL_TERMS}


def test_elbow_work_penalty_charges_work_both_ways_per_joule() -> None:
    # 2 N m over 0.01 rad is 0.02 J of work, whichever way the elbow turns
    assert elbow_work_penalty(2.0, 0.01, 3.0) == pytest.approx(-0.06)
    assert elbow_work_penalty(2.0, -0.01, 3.0) == pytest.approx(-0.06)
    assert elbow_work_penalty(-2.0, 0.01, 0.0) == 0.0


def test_the_elbow_rate_penalty_cap_bounds_r_vel_per_step() -> None:
    """As printed, r_vel is (|dq2| - 6)^2 a step: 196 at 20 rad/s; capped, at most the cap."""
    assert _terms([0.0, -0.3], dq2=20.0)["r_vel"] == pytest.approx(-196.0)
    capped = RewardConfig(elbow_vel_penalty_cap=1.0)
    terms = reward_terms(
        np.array([0.0, -0.3]), np.zeros(2), -20.0, 0.0, 0.0, False, GEOMETRY, capped
    )
    assert terms["r_vel"] == -1.0
    terms = reward_terms(np.array([0.0, -0.3]), np.zeros(2), 6.5, 0.0, 0.0, False, GEOMETRY, capped)
    assert terms["r_vel"] == pytest.approx(-0.25)  # under the cap: as printed
