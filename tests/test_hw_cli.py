"""``acromonk hw check`` / ``hw zero`` over the virtual moteus, and their one-line errors."""

from __future__ import annotations

import asyncio
import csv
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from moteus.protocol import Register

from acromonk_bt.cli import main
from acromonk_bt.hw import open_backend
from acromonk_bt.hw.config import load_hw_config

VIRTUAL = Path(__file__).resolve().parents[1] / "configs" / "virtual.yaml"


def test_check_prints_motor_and_imu_and_moves_nothing(capsys):
    assert main(["hw", "check", "--hw-config", str(VIRTUAL)]) == 0
    out = capsys.readouterr().out
    assert "motor 1 on virtual acromonk_virtual" in out
    assert "STOPPED" in out and "none" in out
    # hanging at B on the measured robot: link_2 at q1 + q2 = -2.507 rad; the virtual IMU's
    # attitude has the sim's 0.01 rad noise, so within 4 sigma
    imu_row = out.splitlines()[out.splitlines().index("IMU (virtual)") + 3]
    assert float(imu_row.split()[0]) == pytest.approx(-2.5072, abs=0.04)
    assert "e-stop (moteus aux2 pin 0): released" in out


def test_zero_makes_the_elbow_read_zero(capsys):
    assert main(["hw", "zero", "--hw-config", str(VIRTUAL)]) == 0
    out = capsys.readouterr().out.strip()
    match = re.fullmatch(r"elbow zeroed: read (\S+) rad, now (\S+) rad", out)
    assert match is not None, out
    # the encoder's noise is 0.002 rad: B's elbow angle, then zero, within 4 sigma
    assert float(match[1]) == pytest.approx(-2.0, abs=0.008)
    assert float(match[2]) == pytest.approx(0.0, abs=0.008)


def test_an_absent_bus_is_a_one_line_usage_error(tmp_path, capsys):
    config = yaml.safe_load(VIRTUAL.read_text())
    config["bus"] = {"transport": "python-can", "interface": "socketcan", "channel": "nocan9"}
    config["imu"] = {"source": "none"}
    del config["virtual"]
    path = tmp_path / "bench.yaml"
    path.write_text(yaml.safe_dump(config))
    assert main(["hw", "check", "--hw-config", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"acromonk: error: {path}: cannot open python-can socketcan nocan9")
    assert "\n" not in err


def test_a_bad_config_is_a_one_line_usage_error(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text("motor:\n  id: 300\n")
    assert main(["hw", "zero", "--hw-config", str(path)]) == 2
    assert capsys.readouterr().err.strip() == (
        f"acromonk: error: {path}: motor.id = 300 is out of range (hint: use [1, 126])"
    )


def test_hw_run_stops_on_ctrl_c_with_exit_code_130(tmp_path):
    """``acromonk run --backend hw`` over the virtual moteus, interrupted mid-mission."""
    log_path = tmp_path / "ticks.csv"
    config = yaml.safe_load(VIRTUAL.read_text())
    # Ctrl-C is under test, not the host's timing: lenient monitors and the light plant
    config["motor"].update(
        watchdog_timeout_s=0.5, velocity_limit_rad_s=40.0, velocity_noise_rad_s=0.0
    )
    config["imu"]["gyro_noise_rad_s"] = 0.0  # the pinned plant's sensors are ideal
    config["control"].update(rate_hz=50.0, deadline_margin_s=0.1)
    config["virtual"]["plant"] = "pinned"
    lenient = tmp_path / "virtual.yaml"
    lenient.write_text(yaml.safe_dump(config))
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "acromonk_bt.cli",
            "run",
            "--backend",
            "hw",
            "--hw-config",
            str(lenient),
            "--hw-log",
            str(log_path),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    deadline = time.monotonic() + 60.0
    while time.monotonic() < deadline:  # wait until the mission is ticking
        if log_path.exists() and len(log_path.read_text().splitlines()) > 20:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert err.strip().splitlines()[-1] == "acromonk: run: motor stopped: interrupted by SIGINT"
    with log_path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    assert rows[-1]["event"] == "interrupted by SIGINT"
    assert [int(r["tick"]) for r in rows[:-1]] == list(range(len(rows) - 1))


@pytest.mark.slow
def test_hw_run_completes_forward_5x_over_the_virtual_moteus(tmp_path, capsys):
    """The whole mission over the real protocol path, the EKF in the loop, MuJoCo as plant."""
    config = yaml.safe_load(VIRTUAL.read_text())
    config["motor"]["watchdog_timeout_s"] = 2.0  # the stack is under test, not the host
    config["control"]["deadline_margin_s"] = 1.0
    lenient = tmp_path / "virtual.yaml"
    lenient.write_text(yaml.safe_dump(config))
    log_path = tmp_path / "ticks.csv"
    argv = ["run", "--backend", "hw", "--hw-config", str(lenient), "--controller", "tvlqr"]
    assert main([*argv, "--estimator", "ekf", "--hw-log", str(log_path)]) == 0
    out = capsys.readouterr().out
    assert "mission forward_5x: success (mission complete); bars advanced 5" in out
    with log_path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    # every tick of the flown mission is logged: as many rows as its length at the control
    # rate (the mission's length, ~11 s for forward_5x, not a fixed count)
    ticks = [r for r in rows if r["tick"]]
    flown_s = float(ticks[-1]["time_s"]) - float(ticks[0]["time_s"])
    assert flown_s > 5.0, flown_s
    assert rows[-1]["event"] == "closed"
    assert len(ticks) >= 0.99 * flown_s * config["control"]["rate_hz"], (len(ticks), flown_s)


def test_a_query_whose_first_reply_is_lost_still_reads_the_motor():
    """A busy bus or machine can lose one reply; hw check and zero must not call that an
    absent motor (the query is asked again, up to three times)."""
    backend = open_backend(load_hw_config(VIRTUAL))
    transport = backend._transport
    cycle = transport.cycle
    calls = []

    async def first_reply_lost(*args, **kwargs):
        calls.append(1)
        if len(calls) == 1:
            await asyncio.sleep(10.0)  # never answers within the query's timeout
        return await cycle(*args, **kwargs)

    transport.cycle = first_reply_lost
    try:
        values, _ = backend.query()
    finally:
        transport.cycle = cycle
        backend.close()
    assert len(calls) == 2
    assert Register.POSITION in values
