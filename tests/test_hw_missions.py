"""Every shipped mission flies unchanged on the virtual robot, as a user types it:
``acromonk run --backend hw --hw-config configs/virtual.yaml --tree trees/<mission>.yaml``.

The real protocol path end to end (runner -> HwBackend -> CAN -> virtual moteus -> the
MuJoCo scene in its own process, in real time) with the shipped config's monitors: the
20 ms deadline, the 20 rad/s elbow rate, the 3.5 N m clamp. The missions are read from
trees/ as shipped (another change to a plan or a tree is tested here as it lands). Real
time: every mission but the single swing is marked slow. benchmarks/bench_virtual_load.py
flies them over seeds 0-9, idle and beside CPU burners.
"""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

from acromonk_bt.behaviors.loader import load_mission

ROOT = Path(__file__).resolve().parents[1]
VIRTUAL_YAML = ROOT / "configs" / "virtual.yaml"
MOTOR_LIMIT_NM = 3.5  # the qdd100's limit in every hardware config (configs/README.md)
SHORT = {"single_bf"}  # one swing: a few seconds of real time
MISSIONS = sorted(path.stem for path in (ROOT / "trees").glob("*.yaml"))


def _mission_param(name: str):
    marks = [] if name in SHORT else [pytest.mark.slow]
    return pytest.param(name, marks=marks, id=name)


def test_the_shipped_missions_are_all_here():
    expected = {
        "forward_5x",
        "forward_5x_flow",
        "backward_3x",
        "recovery_demo",
        "irregular_ladder",
        "range_ladder",
        "there_and_back",
        "single_bf",
    }
    assert expected <= set(MISSIONS)


@pytest.mark.parametrize("name", [_mission_param(name) for name in MISSIONS])
def test_the_mission_completes_on_the_virtual_robot(name, tmp_path, monkeypatch):
    tree = ROOT / "trees" / f"{name}.yaml"
    mission = load_mission(tree)
    log_path, report_path = tmp_path / "hw_log.csv", tmp_path / "run.json"
    monkeypatch.setenv("MUJOCO_GL", "disable")
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "acromonk_bt.cli",
            "run",
            "--backend",
            "hw",
            "--hw-config",
            str(VIRTUAL_YAML),
            "--tree",
            str(tree),
            "--seed",
            "0",
            "--hw-log",
            str(log_path),
            "--json",
            str(report_path),
            "--runs-dir",
            str(tmp_path / "runs"),
            "--no-record",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=mission.max_time_s + 120.0,  # real time, plus start-up on a busy machine
    )
    with log_path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    assert done.returncode == 0, done.stderr.strip().splitlines()[-1:] or rows[-1]["event"]
    report = json.loads(report_path.read_text())
    assert report["success"] and report["bars_advanced"] != 0
    # the motor was stopped and the bus closed at the end, with no stop on the way
    assert rows[-1]["event"] == "closed"
    assert [r["event"] for r in rows[1:-1] if r["event"]] == []
    # no request reached the clamp: the mission's own torques all stay within the motor
    requested = [abs(float(r["torque_request_nm"])) for r in rows if r["torque_request_nm"]]
    assert max(requested) <= MOTOR_LIMIT_NM
