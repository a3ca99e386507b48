"""Every safety path of the hardware backend, hardware-in-the-loop on a virtual CAN bus.

Each fault ends with a stop command on the bus within two control periods of the fault,
a one-line reason, a non-zero exit code and a tick log that is complete up to the fault.
"""

from __future__ import annotations

import csv
import logging
import math
import os
import re
import signal
import subprocess
import sys
import textwrap
import threading
import time
import uuid
from dataclasses import dataclass
from pathlib import Path

import can
import pytest
import yaml
from moteus.protocol import Mode, Register, parse_registers

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.hw import FaultPlan, SafetyStop, open_backend
from acromonk_bt.hw.config import parse_hw_config

# Slow and lenient on purpose: on a loaded 2-core machine a thread can wait tens of ms for
# a core (benchmarks/bench_can.py); the tests must not trip the monitors by themselves.
RATE_HZ = 25.0
PERIOD_S = 1.0 / RATE_HZ
MARGIN_S = 0.03
WATCHDOG_S = 0.2
REALTIME_PRIORITY = 10  # configs/virtual.yaml's
VIRTUAL_YAML = Path(__file__).resolve().parents[1] / "configs" / "virtual.yaml"
FAULT_AT = 15  # command count at which a fault is injected: mid-swing (the robot falls from B)


def _config(channel: str, **motor: float) -> object:
    return parse_hw_config(
        {
            "bus": {"transport": "python-can", "interface": "virtual", "channel": channel},
            # the pinned plant's sensors are ideal
            "motor": {"watchdog_timeout_s": WATCHDOG_S, "velocity_noise_rad_s": 0.0, **motor},
            "imu": {"source": "virtual", "gyro_noise_rad_s": 0.0},
            # real-time scheduling where permitted: a busy machine must not trip the monitors
            "control": {
                "rate_hz": RATE_HZ,
                "deadline_margin_s": MARGIN_S,
                "realtime_priority": REALTIME_PRIORITY,
            },
            # ideal sensors: one pre-start sample shows the robot at rest, and command 1 is
            # the only stop before the torque commands (the window: test_hw_virtual.py)
            "start": {"rest_window_s": PERIOD_S},
            "estop": {"source": "moteus_aux", "aux_port": 2, "pin": 0, "pressed_level": 1},
            "virtual": {"plant": "pinned"},
        },
        where="test config",
    )


@dataclass
class BusFrame:
    time_s: float
    to_motor: bool
    command: dict
    response: dict


class BusMonitor:
    """A passive listener on the virtual channel: every frame, decoded, with its time."""

    def __init__(self, channel: str) -> None:
        self._bus = can.Bus(interface="virtual", channel=channel)
        self.frames: list[BusFrame] = []
        self._running = True
        self._thread = threading.Thread(target=self._listen, daemon=True)
        self._thread.start()

    def _listen(self) -> None:
        while self._running:
            msg = self._bus.recv(timeout=0.01)
            if msg is not None:
                parsed = parse_registers(bytes(msg.data))
                to_motor = (msg.arbitration_id >> 8) & 0x7F == 0
                self.frames.append(
                    BusFrame(msg.timestamp, to_motor, parsed.command, parsed.response)
                )

    def close(self) -> None:
        time.sleep(0.05)
        self._running = False
        self._thread.join()
        self._bus.shutdown()

    def commands(self) -> list[BusFrame]:
        return [f for f in self.frames if f.to_motor and Register.MODE in f.command]

    def first_stop_after(self, t_s: float) -> BusFrame:
        stops = [
            f
            for f in self.commands()
            if f.command[Register.MODE] == Mode.STOPPED and f.time_s >= t_s
        ]
        assert stops, "no stop command on the bus"
        return stops[0]

    def position_commands(self) -> list[BusFrame]:
        return [f for f in self.commands() if f.command[Register.MODE] == Mode.POSITION]


def _run(backend, torque_nm=lambda k: 1.0, ticks: int = 200, on_tick=None) -> SafetyStop | None:
    """A runner's loop: read, command, step; returns the stop that ended it."""
    try:
        backend.reset(InitialCondition(fixed_point=FixedPoint.B))
        for k in range(ticks):
            backend.read()
            if on_tick is not None:
                on_tick(k)
            backend.apply(torque_nm(k))
            backend.step()
    except SafetyStop as stop:
        return stop
    finally:
        backend.close()
    return None


def _log_rows(path: Path) -> list[dict]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def _assert_complete_log(path: Path, reason: str) -> list[dict]:
    rows = _log_rows(path)
    assert rows[0]["event"] == "reset"
    ticks = [int(r["tick"]) for r in rows[:-1]]
    assert ticks == list(range(len(ticks))), "a tick is missing from the log"
    assert rows[-1]["event"] == reason
    return rows


@pytest.fixture
def hil(tmp_path):
    """(make_backend(faults, **motor), monitor, log path) on a fresh virtual channel."""
    channel = f"acromonk-test-{uuid.uuid4().hex[:8]}"
    monitor = BusMonitor(channel)
    log_path = tmp_path / "hw_log.csv"

    def make(faults: FaultPlan | None = None, **motor: float):
        return open_backend(_config(channel, **motor), log_path=log_path, faults=faults)

    yield make, monitor, log_path
    monitor.close()


def _nth_command(monitor: BusMonitor, n: int) -> BusFrame:
    return monitor.position_commands()[n - 2]  # command 1 is the pre-start stop


def test_clean_run_ends_with_stop_and_a_closed_log(hil):
    make, monitor, log_path = hil
    assert _run(make(), ticks=12) is None
    monitor.close()
    commands = monitor.position_commands()
    assert len(commands) == 12
    for frame in commands:  # torque mode exactly as the issue asks
        assert frame.command[Register.COMMAND_KP_SCALE] == 0.0
        assert frame.command[Register.COMMAND_KD_SCALE] == 0.0
        assert frame.command[Register.COMMAND_FEEDFORWARD_TORQUE] == pytest.approx(1.0)
        assert frame.command[Register.COMMAND_TIMEOUT] == pytest.approx(WATCHDOG_S)
    assert monitor.commands()[-1].command[Register.MODE] == Mode.STOPPED
    rows = _log_rows(log_path)
    assert [r["event"] for r in rows[:1] + rows[-1:]] == ["reset", "closed"]
    # the robot falls from B and swings: the elbow moves under 1 N m
    assert abs(float(rows[-2]["elbow_vel_rad_s"])) > 0.5


def test_dropped_replies_stop_the_motor(hil, caplog):
    make, monitor, log_path = hil
    with caplog.at_level(logging.WARNING, logger="acromonk_bt.hw.backend"):
        stop = _run(make(FaultPlan(drop_replies_from=FAULT_AT)))
    monitor.close()
    assert stop is not None and stop.exit_code != 0
    assert "no reply from motor 1" in stop.reason and "\n" not in stop.reason
    # the stop went out unanswered too, and the operator is told so
    assert any("stop command sent, no reply" in r.getMessage() for r in caplog.records)
    t_fault = _nth_command(monitor, FAULT_AT).time_s
    assert monitor.first_stop_after(t_fault).time_s - t_fault <= 2 * PERIOD_S
    _assert_complete_log(log_path, stop.reason)


def test_late_replies_past_the_deadline_stop_the_motor(hil):
    make, monitor, log_path = hil
    stop = _run(make(FaultPlan(delay_replies_from=FAULT_AT, reply_delay_s=2 * MARGIN_S)))
    monitor.close()
    assert stop is not None and stop.exit_code != 0
    assert stop.reason.startswith("deadline:")
    t_fault = _nth_command(monitor, FAULT_AT).time_s
    assert monitor.first_stop_after(t_fault).time_s - t_fault <= 2 * PERIOD_S
    _assert_complete_log(log_path, stop.reason)


class _HoldingHost:
    """A host that holds CPU 0 of the machine for 30 ms between any two steal readings."""

    def __init__(self) -> None:
        self._reads = 0

    def read(self) -> tuple[float, float]:
        self._reads += 1
        return (0.03 * self._reads, 0.0)

    def close(self) -> None:
        pass


def test_a_deadline_stop_says_how_long_the_host_held_the_machine(hil, monkeypatch):
    """A virtual machine its host stopped (steal time): the stop is the same, and its reason
    says so, telling a frozen machine from a late loop. No steal: the reason as before."""
    monkeypatch.setattr("acromonk_bt.hw.backend.StealClock", _HoldingHost)
    make, monitor, log_path = hil
    stop = _run(make(FaultPlan(delay_replies_from=FAULT_AT, reply_delay_s=2 * MARGIN_S)))
    monitor.close()
    assert stop is not None and stop.exit_code != 0
    assert re.fullmatch(
        r"deadline: no reply from motor 1 within 30\.00 ms \(tick \d+\); the host held a CPU "
        r"of this machine for 30 ms of the last \d+\.\d\d s \(steal time, /proc/stat\)",
        stop.reason,
    ), stop.reason
    t_fault = _nth_command(monitor, FAULT_AT).time_s
    assert monitor.first_stop_after(t_fault).time_s - t_fault <= 2 * PERIOD_S
    _assert_complete_log(log_path, stop.reason)


def test_motor_fault_mid_swing_stops_the_motor(hil):
    make, monitor, log_path = hil
    stop = _run(make(FaultPlan(fault_from=FAULT_AT, fault_code=33)))
    monitor.close()
    assert stop is not None and stop.exit_code != 0
    assert stop.reason == "motor 1 reports fault 33 (motor driver fault)"
    replies = [f for f in monitor.frames if not f.to_motor and f.response.get(Register.FAULT)]
    t_fault = replies[0].time_s
    assert replies[0].response[Register.MODE] == Mode.FAULT
    assert monitor.first_stop_after(t_fault).time_s - t_fault <= 2 * PERIOD_S
    rows = _assert_complete_log(log_path, stop.reason)
    assert abs(float(rows[-2]["elbow_vel_rad_s"])) > 0.5, "not mid-swing"
    assert int(rows[-2]["fault"]) == 33


def test_imu_dropout_stops_the_motor(hil):
    make, monitor, log_path = hil
    stop = _run(make(FaultPlan(imu_dropout_from=FAULT_AT)))
    monitor.close()
    assert stop is not None and stop.exit_code != 0
    assert stop.reason == "IMU: no reading for 2 consecutive ticks"
    t_fault = _nth_command(monitor, FAULT_AT).time_s
    assert monitor.first_stop_after(t_fault).time_s - t_fault <= 2 * PERIOD_S
    rows = _assert_complete_log(log_path, stop.reason)
    assert rows[-2]["valid"] == "0"  # the tolerated dropout is flagged, not hidden


def test_torque_request_of_50_nm_stops_the_motor_and_never_reaches_the_bus(hil):
    make, monitor, log_path = hil
    stop = _run(make(), torque_nm=lambda k: 50.0 if k == FAULT_AT else 1.0)
    monitor.close()
    assert stop is not None and stop.exit_code != 0
    assert stop.reason == "torque request +50.00 N m exceeds the abort threshold 8.00 N m"
    commands = monitor.position_commands()
    assert len(commands) == FAULT_AT
    assert max(abs(f.command[Register.COMMAND_FEEDFORWARD_TORQUE]) for f in commands) <= 3.5
    t_last = commands[-1].time_s
    assert monitor.first_stop_after(t_last).time_s - t_last <= 2 * PERIOD_S
    _assert_complete_log(log_path, stop.reason)


def test_torque_beyond_the_limit_is_clamped(hil):
    make, monitor, _ = hil
    assert _run(make(), torque_nm=lambda k: -5.0, ticks=3) is None
    monitor.close()
    sent = [f.command[Register.COMMAND_FEEDFORWARD_TORQUE] for f in monitor.position_commands()]
    assert sent == pytest.approx([-3.5] * 3)
    limits = [f.command[Register.COMMAND_POSITION_MAX_TORQUE] for f in monitor.position_commands()]
    assert limits == pytest.approx([3.5] * 3)


def test_elbow_rate_beyond_the_limit_stops_the_motor(hil):
    make, monitor, log_path = hil
    stop = _run(make(velocity_limit_rad_s=5.0), torque_nm=lambda k: 3.5)
    monitor.close()
    assert stop is not None and stop.reason.startswith("elbow rate ")
    assert stop.reason.endswith("exceeds the limit 5.00 rad/s")
    rows = _assert_complete_log(log_path, stop.reason)
    assert abs(float(rows[-2]["elbow_vel_rad_s"])) > 5.0


def test_estop_button_mid_swing_stops_the_motor(hil):
    make, monitor, log_path = hil
    stop = _run(make(FaultPlan(estop_from=FAULT_AT, estop_gpio=(0, 0b1))))
    monitor.close()
    assert stop is not None and stop.exit_code != 0
    assert stop.reason == "e-stop pressed (moteus aux2 pin 0)"
    pressed = [f for f in monitor.frames if not f.to_motor and f.response.get(0x05F)]
    t_fault = pressed[0].time_s
    assert monitor.first_stop_after(t_fault).time_s - t_fault <= 2 * PERIOD_S
    _assert_complete_log(log_path, stop.reason)


def test_estop_pressed_before_the_start_refuses_to_start(hil):
    make, monitor, _ = hil
    stop = _run(make(FaultPlan(estop_from=0, estop_gpio=(0, 0b1))))
    monitor.close()
    assert stop is not None and stop.reason == "e-stop pressed (moteus aux2 pin 0)"
    assert monitor.position_commands() == []  # no torque was ever commanded


def test_software_estop_from_another_thread(hil):
    make, monitor, log_path = hil
    backend = make()
    pressed_at: list[float] = []

    def press(k: int) -> None:
        if k == FAULT_AT:
            pressed_at.append(time.time())
            threading.Thread(target=backend.estop, args=("operator e-stop",)).start()

    stop = _run(backend, on_tick=press)
    monitor.close()
    assert stop is not None and stop.reason == "operator e-stop" and stop.exit_code != 0
    assert monitor.first_stop_after(pressed_at[0]).time_s - pressed_at[0] <= 2 * PERIOD_S
    _assert_complete_log(log_path, stop.reason)


def _overrun_stops_the_motor(
    backend, monitor: BusMonitor, log_path: Path, overrun_s: float, within_s: float
) -> None:
    """A controller tick that takes ``overrun_s``: the next tick is late, and instead of its
    torque a stop command goes out at once (within ``within_s`` of the slow tick's end)."""
    ended: list[float] = []

    def slow(k: int) -> None:
        if k == FAULT_AT:
            time.sleep(overrun_s)
            ended.append(time.time())

    stop = _run(backend, on_tick=slow)
    monitor.close()
    assert stop is not None and stop.reason.startswith(f"deadline: tick {FAULT_AT + 1} started")
    assert monitor.first_stop_after(ended[0]).time_s - ended[0] <= within_s
    late_torques = [f for f in monitor.position_commands() if f.time_s >= ended[0]]
    assert late_torques == []  # the late tick's torque never reached the motor
    _assert_complete_log(log_path, stop.reason)


def test_runner_overrun_misses_the_deadline(hil):
    make, monitor, log_path = hil
    _overrun_stops_the_motor(make(), monitor, log_path, 2 * PERIOD_S, 2 * PERIOD_S)


def test_runner_overrun_over_the_virtual_robot_stops_the_motor(tmp_path):
    """configs/virtual.yaml as shipped (the MuJoCo plant in its own process, 300 Hz, 20 ms):
    the plant keeps no tick waiting, a slow controller tick is still caught."""
    raw = yaml.safe_load(VIRTUAL_YAML.read_text())
    raw["bus"]["channel"] = f"acromonk-test-{uuid.uuid4().hex[:8]}"
    config = parse_hw_config(raw, where=str(VIRTUAL_YAML))
    margin_s = config.control.deadline_margin_s
    monitor = BusMonitor(config.bus.channel)
    log_path = tmp_path / "hw_log.csv"
    backend = open_backend(config, log_path=log_path)
    _overrun_stops_the_motor(backend, monitor, log_path, 3 * margin_s, margin_s)


def test_sigint_mid_swing_stops_the_motor(hil):
    make, monitor, log_path = hil
    sent_at: list[float] = []

    def interrupt(k: int) -> None:
        if k == FAULT_AT:
            sent_at.append(time.time())
            os.kill(os.getpid(), signal.SIGINT)

    previous = signal.getsignal(signal.SIGINT)
    stop = _run(make(), on_tick=interrupt)
    monitor.close()
    assert signal.getsignal(signal.SIGINT) is previous, "handler not restored"
    assert stop is not None and stop.reason == "interrupted by SIGINT" and stop.exit_code == 130
    assert monitor.first_stop_after(sent_at[0]).time_s - sent_at[0] <= 2 * PERIOD_S
    _assert_complete_log(log_path, stop.reason)


def test_a_second_signal_while_nobody_ticks_exits_and_the_watchdog_stops_the_motor(hil):
    make, _, _ = hil
    backend = make()
    previous = signal.getsignal(signal.SIGINT)
    backend.reset(InitialCondition(fixed_point=FixedPoint.B))
    backend.apply(1.0)
    backend.step()
    os.kill(os.getpid(), signal.SIGINT)  # pending: the caller is busy elsewhere
    with pytest.raises(SystemExit) as info:
        os.kill(os.getpid(), signal.SIGINT)
    assert info.value.code == 130
    assert signal.getsignal(signal.SIGINT) is previous
    time.sleep(1.5 * WATCHDOG_S)
    values, _ = backend.query()
    backend.close()
    assert values[Register.MODE] == Mode.TIMEOUT  # the motor stopped by itself
    assert values[Register.TORQUE] == 0.0


def test_sigterm_ends_the_process_with_the_motor_stopped(tmp_path):
    """A separate process: exit code, one-line reason on stderr, and a stop on the bus."""
    channel = f"acromonk-test-{uuid.uuid4().hex[:8]}"
    log_path = tmp_path / "hw_log.csv"
    script = textwrap.dedent(
        f"""
        import sys
        from acromonk_bt.backend import FixedPoint, InitialCondition
        from acromonk_bt.hw import SafetyStop, open_backend
        from acromonk_bt.hw.config import parse_hw_config
        config = parse_hw_config({{
            "bus": {{"transport": "python-can", "interface": "virtual", "channel": "{channel}"}},
            "imu": {{"source": "virtual", "gyro_noise_rad_s": 0.0}},
            "virtual": {{"plant": "pinned"}},
            "motor": {{"watchdog_timeout_s": {WATCHDOG_S}, "velocity_noise_rad_s": 0.0}},
            "control": {{"rate_hz": {RATE_HZ}, "deadline_margin_s": {MARGIN_S}}},
            "start": {{"rest_window_s": {PERIOD_S}}}}})
        backend = open_backend(config, log_path=r"{log_path}")
        try:
            backend.reset(InitialCondition(fixed_point=FixedPoint.B))
            print("running", flush=True)
            while True:
                backend.apply(1.0)
                backend.step()
        except SafetyStop as stop:
            print(f"acromonk: stopped: {{stop.reason}}", file=sys.stderr)
            sys.exit(stop.exit_code)
        finally:
            backend.close()
        """
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    assert proc.stdout.readline().strip() == "running"
    time.sleep(0.4)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=10)
    assert proc.returncode == 143
    assert err.strip().splitlines()[-1] == "acromonk: stopped: interrupted by SIGTERM"
    rows = _assert_complete_log(log_path, "interrupted by SIGTERM")
    assert len(rows) > 5
    assert not math.isnan(float(rows[-2]["elbow_pos_rad"]))
