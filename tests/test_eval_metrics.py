"""`acromonk metrics` on the authors' robot logs (Table IV) and on our own tick logs."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from acromonk_bt.cli import main
from acromonk_bt.eval.logs import read_log, swing_index, write_tick_log
from acromonk_bt.metrics import METRIC_KEYS
from acromonk_bt.runner import TickLog


def test_the_authors_5x_log_gives_the_papers_table_iv_pd_column(upstream_dir, capsys):
    """Table IV, PD: 3.506 N m, 0.119 rad, 0.682 rad/s, 0.709 N m, 8.939 J, 11.322 s."""
    path = upstream_dir / "hardware" / "BF_pd_5x.csv"
    assert main(["metrics", "--format", "upstream", str(path)]) == 0
    text = capsys.readouterr().out
    for printed in ("8.939", "3.506", "11.322", "0.119", "0.682", "0.709"):
        assert printed in text
    assert main(["metrics", "--json", str(path)]) == 0
    report = json.loads(capsys.readouterr().out)
    assert set(report["totals"]) == set(METRIC_KEYS)
    assert report["swings"] == 5 and len(report["per_swing"]) == 5
    totals, paper = report["totals"], report["table_iv"]
    assert totals["energy_j"] == pytest.approx(8.939, abs=5e-4)
    assert totals["max_torque_nm"] == pytest.approx(3.506, abs=5e-4)
    assert totals["duration_s"] == pytest.approx(11.322, abs=5e-4)
    assert paper["rms_pos_rad"] == pytest.approx(0.119, abs=5e-4)
    assert paper["rms_vel_rad_s"] == pytest.approx(0.682, abs=5e-4)
    assert paper["rms_torque_nm"] == pytest.approx(0.709, abs=5e-4)
    # each swing of the robot lasted about 1.95 s (Table IV single swing: 1.944 s)
    for swing in report["per_swing"]:
        assert 1.85 <= swing["duration_s"] <= 2.0


def test_swings_are_the_contiguous_runs():
    flags = np.array([0, 1, 1, 2, 0, 1, 2, 1], dtype=float) == 1
    assert swing_index(flags).tolist() == [-1, 0, 0, -1, -1, 1, -1, 2]


def _tick_log(n: int, period_s: float) -> TickLog:
    log = TickLog(n + 5)  # capacity beyond the ticks written: only n rows are kept
    t = np.arange(n) * period_s
    log.n = n
    log.time_s[:n] = t
    log.x[:n, 1] = np.sin(t)
    log.x[:n, 3] = np.cos(t)
    log.elbow_vel_rad_s[:n] = np.cos(t)
    log.elbow_torque_nm[:n] = 2.0
    log.u_cmd_nm[:n] = 2.0
    log.x_des[: n // 2] = 0.0
    log.u_des_nm[: n // 2] = 1.5
    log.swing[: n // 2] = 0
    log.support[:n] = 1
    return log


def test_our_tick_log_round_trips_and_gives_the_runners_metrics(tmp_path, capsys):
    log = _tick_log(301, 0.01)
    path = tmp_path / "run.csv"
    write_tick_log(path, log)
    back = read_log(path)
    assert back.fmt == "acromonk" and back.time_s.size == 301 and back.n_swings == 1
    ours, runners = back.metrics(), log.metrics()
    for key in METRIC_KEYS:
        assert getattr(ours, key) == pytest.approx(getattr(runners, key), nan_ok=True)
    # signed work of tau = 2 N m over sin(t) from 0 to 3 s: 2 sin(3), to the sum's accuracy
    assert ours.energy_j == pytest.approx(2.0 * math.sin(3.0), abs=0.02)
    assert ours.rms_torque_nm == pytest.approx(0.5)
    assert main(["metrics", "--json", str(path)]) == 0
    assert json.loads(capsys.readouterr().out)["totals"]["duration_s"] == pytest.approx(3.0)


@pytest.mark.parametrize(
    "text, problem",
    [
        ("", "empty"),
        ("a,b\n1,2\n", "neither"),
        ("meas_time,elbow_meas_tau\n0.1,2\n", "missing column"),
        ("time_s,u_cmd_nm\n0,1\n", "missing column"),
        ("time_s,u_cmd_nm\n", "no rows"),
    ],
)
def test_bad_logs_are_one_line_errors_with_exit_2(tmp_path, capsys, text, problem):
    path = tmp_path / "bad.csv"
    path.write_text(text, encoding="utf-8")
    assert main(["metrics", str(path)]) == 2
    err = capsys.readouterr().err
    assert problem in err and str(path) in err and err.count("\n") == 1


def test_non_numeric_and_missing_files_exit_2(tmp_path, capsys):
    log = _tick_log(10, 0.01)
    path = tmp_path / "run.csv"
    write_tick_log(path, log)
    path.write_text(path.read_text(encoding="utf-8").replace("0.01,", "x,", 1), encoding="utf-8")
    assert main(["metrics", str(path)]) == 2
    assert "non-numeric" in capsys.readouterr().err
    assert main(["metrics", str(tmp_path / "absent.csv")]) == 2
    assert "cannot read" in capsys.readouterr().err
