"""Table IV metrics against closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest

from acromonk_bt.metrics import METRIC_KEYS, compute_metrics


def test_energy_is_the_signed_work_of_the_elbow():
    """tau = 2 N m against dq2 = 3 rad/s for 1 s is 6 J; reversing the motion gives -6 J."""
    t = np.linspace(0.0, 1.0, 301)
    ones = np.ones_like(t)
    nan = np.full_like(t, math.nan)
    m = compute_metrics(t, 0 * t, 3.0 * ones, 2.0 * ones, nan, nan, nan)
    assert m.energy_j == pytest.approx(6.0, rel=1e-12)
    back = compute_metrics(t, 0 * t, -3.0 * ones, 2.0 * ones, nan, nan, nan)
    assert back.energy_j == pytest.approx(-6.0, rel=1e-12)
    assert m.duration_s == pytest.approx(1.0)
    assert m.max_torque_nm == 2.0


def test_energy_of_a_sinusoid_integrates_to_its_closed_form():
    """tau = sin(w t), dq2 = sin(w t) over one period: the work is pi / w."""
    w = 2.0 * math.pi
    t = np.linspace(0.0, 1.0, 3001)
    s = np.sin(w * t)
    nan = np.full_like(t, math.nan)
    assert compute_metrics(t, 0 * t, s, s, nan, nan, nan).energy_j == pytest.approx(0.5, rel=1e-3)


def test_rms_errors_use_only_ticks_with_a_plan_and_the_mask():
    t = np.arange(10) * 0.01
    q2 = np.zeros(10)
    q2_des = np.full(10, math.nan)
    q2_des[2:6] = [0.1, -0.1, 0.1, -0.1]
    dq2 = np.full(10, 1.0)
    dq2_des = np.where(np.isnan(q2_des), math.nan, 0.5)
    tau = np.full(10, 1.0)
    u_des = np.where(np.isnan(q2_des), math.nan, 1.3)
    m = compute_metrics(t, q2, dq2, tau, q2_des, dq2_des, u_des)
    assert m.rms_pos_rad == pytest.approx(0.1)
    assert m.rms_vel_rad_s == pytest.approx(0.5)
    assert m.rms_torque_nm == pytest.approx(0.3)
    mask = np.zeros(10, dtype=bool)
    mask[2:4] = True
    part = compute_metrics(t, q2, dq2, tau, q2_des, dq2_des, u_des, mask)
    assert part.duration_s == pytest.approx(0.02)  # two ticks and the step to the next
    assert part.energy_j == pytest.approx(2 * 1.0 * 1.0 * 0.01)


def test_no_plan_no_ticks():
    t = np.arange(5) * 0.01
    nan = np.full(5, math.nan)
    m = compute_metrics(t, 0 * t, 0 * t, 0 * t, nan, nan, nan)
    assert math.isnan(m.rms_pos_rad) and m.as_dict()["rms_pos_rad"] is None
    empty = compute_metrics(t, 0 * t, 0 * t, 0 * t, nan, nan, nan, np.zeros(5, dtype=bool))
    assert empty.duration_s == 0.0 and empty.energy_j == 0.0
    assert tuple(m.as_dict()) == METRIC_KEYS


def test_energy_of_the_authors_5x_log_is_the_papers_table_iv_value(upstream_dir):
    """BF_pd_5x.csv: 8.939 J signed work, max |tau| 3.506 N m (paper Table IV, PD)."""
    import csv

    with open(upstream_dir / "hardware" / "BF_pd_5x.csv", encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    col = {
        k: np.array([float(r[k]) for r in rows])
        for k in ("meas_time", "elbow_meas_tau", "elbow_meas_vel")
    }
    nan = np.full(len(rows), math.nan)
    m = compute_metrics(
        col["meas_time"], nan, col["elbow_meas_vel"], col["elbow_meas_tau"], nan, nan, nan
    )
    assert m.energy_j == pytest.approx(8.939, abs=0.01)
    assert m.max_torque_nm == pytest.approx(3.506, abs=0.001)
