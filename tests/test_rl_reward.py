"""Table III's reward terms against values worked out by hand (numpy only: no extra needed)."""

from __future__ import annotations

import numpy as np
import pytest

from acromonk_bt.ladder import Ladder
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.rl.reward import BFGeometry, g, h, reward_terms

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
