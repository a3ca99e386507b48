"""`acromonk sysid`: damping identified by replaying torques in the contact scene."""

from __future__ import annotations

import json

import numpy as np
import pytest

from acromonk_bt.cli import main
from acromonk_bt.eval.logs import read_log
from acromonk_bt.eval.sysid import (
    Damping,
    FitOptions,
    Replay,
    cost,
    identify,
    read_parameters,
    replay_of_swing,
    scene_damping,
    simulate,
)


def test_the_scene_starts_from_the_urdf_damping():
    assert scene_damping() == Damping(0.044, 0.06)


def test_shgo_recovers_the_damping_a_simulated_log_was_made_with():
    """A 1 s swing driven by 0.6 N m at 1.2 Hz, simulated with (0.09, 0.03): the fit finds them."""
    t = np.arange(0.0, 1.0, 1.0 / 300.0)
    torque = 0.6 * np.sin(2.0 * np.pi * 1.2 * t)
    x0 = np.array([-0.3, -1.0, 0.0, 0.0])
    truth = Damping(0.09, 0.03)
    made = simulate(Replay(t, np.zeros((t.size, 4)), torque, x0), truth)
    result = identify(Replay(t, made, torque, x0), Damping(0.044, 0.06), FitOptions(n_points=8))
    assert result.after.hook_bar_nms_rad == pytest.approx(0.09, abs=0.005)
    assert result.after.elbow_nms_rad == pytest.approx(0.03, abs=0.003)
    assert result.rms_before[0] > 0.1 and result.rms_after[0] < 1e-3


def test_the_first_swing_of_the_5x_log_replays_from_its_initial_state(upstream_dir):
    replay = replay_of_swing(read_log(upstream_dir / "hardware" / "BF_pd_5x.csv"))
    # the paper's BF starts near x_BR0 = [-0.63, -1.87, -0.63, 1.45] and lasts ~1.94 s
    assert replay.x0[:2] == pytest.approx([-0.56, -1.93], abs=0.02)
    assert replay.time_s[-1] == pytest.approx(1.94, abs=0.01)
    simulated = simulate(replay.window(0.2), Damping(0.044, 0.06))
    # open loop over the first 0.2 s, the replay stays within 0.1 rad of the robot
    assert np.max(np.abs(simulated[:, :2] - replay.window(0.2).x[:, :2])) < 0.1


def test_sysid_cli_reduces_the_error_and_writes_scene_parameters(upstream_dir, tmp_path, capsys):
    log = upstream_dir / "hardware" / "BF_pd_5x.csv"
    out = tmp_path / "scene.yaml"
    args = ["sysid", str(log), "--window", "0.5", "--points", "8", "--iters", "1", "--json"]
    assert main([*args, "--write", str(out)]) == 0
    result = json.loads(capsys.readouterr().out)
    replay = replay_of_swing(read_log(log)).window(0.5)
    fitted = read_parameters(out)
    assert fitted == Damping(**result["after"])
    assert cost(replay, fitted) < cost(replay, Damping(0.044, 0.06))
    assert result["rms_pos_rad"]["after"] < result["rms_pos_rad"]["before"]


def test_bad_input_is_a_one_line_error(tmp_path, capsys):
    bad = tmp_path / "p.yaml"
    bad.write_text("contact: {}\n", encoding="utf-8")
    with pytest.raises(Exception, match="not a scene-parameter file"):
        read_parameters(bad)
    log = tmp_path / "log.csv"
    log.write_text("meas_time,x\n0,1\n", encoding="utf-8")
    assert main(["sysid", str(log)]) == 2
    assert main(["sysid", str(log), "--window", "-1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 2 and "--window" in err


@pytest.mark.slow
def test_full_first_swing_fit_reduces_the_rms_error(upstream_dir):
    """The whole first BF swing of the 5x log, SHGO with 32 points and 2 iterations."""
    replay = replay_of_swing(read_log(upstream_dir / "hardware" / "BF_pd_5x.csv"))
    result = identify(replay, scene_damping())
    assert result.rms_after[0] < 0.9 * result.rms_before[0]
    for value in (result.after.hook_bar_nms_rad, result.after.elbow_nms_rad):
        assert 0.0 <= value <= 0.15
