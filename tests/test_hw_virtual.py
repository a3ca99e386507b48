"""The virtual moteus against the real moteus client, and the backend's pre-start checks."""

from __future__ import annotations

import asyncio
import math
import os
import signal
import time
import uuid
from pathlib import Path

import moteus
import numpy as np
import pytest
import yaml
from moteus.protocol import Mode, Register

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.hw import HwBackend, SafetyStop, open_backend, open_virtual
from acromonk_bt.hw.config import HwConfig, parse_hw_config
from acromonk_bt.hw.imu import NoImu
from acromonk_bt.hw.motor import MotorConvention, make_torque_command
from acromonk_bt.hw.plant import PinnedPlant, fixed_point_q
from acromonk_bt.hw.plant_clock import LockstepPlant
from acromonk_bt.hw.safety import rest_bound_rad_s
from acromonk_bt.hw.virtual_moteus import VirtualImu, VirtualMoteus
from acromonk_bt.ladder import Ladder
from acromonk_bt.resources import resource_path

PERIOD_S = 1.0 / 50.0
VIRTUAL_YAML = Path(__file__).resolve().parents[1] / "configs" / "virtual.yaml"


def _channel() -> str:
    return f"acromonk-test-{uuid.uuid4().hex[:8]}"


class Client:
    """The moteus library's own client on a virtual channel, run synchronously."""

    def __init__(self, channel: str) -> None:
        device = moteus.PythonCanDevice(interface="virtual", channel=channel)
        self.transport = moteus.Transport([device])
        self.controller = moteus.Controller(id=1, transport=self.transport)
        self.loop = asyncio.new_event_loop()

    def cycle(self, command) -> dict:
        results = self.loop.run_until_complete(
            asyncio.wait_for(self.transport.cycle([command]), 0.5)
        )
        return results[0].values if results else {}

    def close(self) -> None:
        self.transport.close()
        self.loop.close()


@pytest.fixture
def rig():
    """(device factory, client) on a fresh channel; everything closed afterwards."""
    channel = _channel()
    devices: list[VirtualMoteus] = []

    def make(direction: int = 1, initial: InitialCondition | None = None):
        initial = initial if initial is not None else InitialCondition(fixed_point=FixedPoint.B)
        plant = LockstepPlant(PinnedPlant(control_period_s=PERIOD_S))
        device = VirtualMoteus(channel, plant, convention=MotorConvention(direction))
        device.reset(initial)
        devices.append(device.start())
        return device

    client = Client(channel)
    yield make, client
    client.close()
    for device in devices:
        device.close()


def test_query_reports_the_plant_in_revolutions(rig):
    make, client = rig
    for direction in (1, -1):
        device = make(direction)
        values = client.cycle(client.controller.make_query())
        q2 = device.latest().elbow_pos_rad
        assert values[Register.MODE] == Mode.STOPPED
        assert values[Register.FAULT] == 0
        assert values[Register.POSITION] == pytest.approx(direction * q2 / (2 * math.pi), abs=1e-6)
        assert values[Register.VOLTAGE] == pytest.approx(24.0)
        device.close()


@pytest.mark.parametrize("direction", [1, -1])
def test_torque_commands_drive_the_plant_in_lockstep(rig, direction):
    """The device's plant ends exactly where an offline integration with the same torques does."""
    make, client = rig
    device = make(direction)
    convention = MotorConvention(direction)
    torques = [1.0 * math.sin(0.3 * k) for k in range(20)]
    for torque in torques:
        command = make_torque_command(client.controller, convention, torque, 3.5, 0.1)
        values = client.cycle(command)
        assert values[Register.MODE] == Mode.POSITION
        assert convention.elbow_nm(values[Register.TORQUE]) == pytest.approx(torque, abs=1e-3)
    offline = PinnedPlant(control_period_s=PERIOD_S)
    offline.reset(InitialCondition(fixed_point=FixedPoint.B))
    for torque in torques:
        offline.apply(torque)
        offline.step()
    values = client.cycle(client.controller.make_query())  # brings the plant to this time
    # float32 torque on the wire
    np.testing.assert_allclose(device.plant.plant.x, offline.x, atol=1e-5)
    elbow = convention.elbow_rad(values[Register.POSITION])
    assert elbow == pytest.approx(offline.x[1], abs=1e-5)


def test_watchdog_drops_to_timeout_until_a_stop(rig):
    make, client = rig
    make()
    command = make_torque_command(client.controller, MotorConvention(), 1.0, 3.5, 0.02)
    assert client.cycle(command)[Register.MODE] == Mode.POSITION
    time.sleep(0.06)
    values = client.cycle(client.controller.make_query())
    assert values[Register.MODE] == Mode.TIMEOUT and values[Register.TORQUE] == 0.0
    assert client.cycle(command)[Register.MODE] == Mode.TIMEOUT  # latched
    assert client.cycle(client.controller.make_stop(query=True))[Register.MODE] == Mode.STOPPED


def test_set_output_exact_zeroes_the_position(rig):
    make, client = rig
    make()
    assert abs(client.cycle(client.controller.make_query())[Register.POSITION]) > 0.1
    client.cycle(client.controller.make_set_output_exact(position=0.0, query=True))
    assert client.cycle(client.controller.make_query())[Register.POSITION] == pytest.approx(0.0)


# the pinned plant's sensors are ideal: no noise, so a short pre-start window will do
IDEAL_SENSORS = {"motor": {"velocity_noise_rad_s": 0.0}, "imu": {"gyro_noise_rad_s": 0.0}}


def _pinned_config(channel: str) -> HwConfig:
    return parse_hw_config(
        {
            "bus": {"interface": "virtual", "channel": channel},
            "imu": {"source": "virtual", **IDEAL_SENSORS["imu"]},
            "motor": {"watchdog_timeout_s": 0.1, **IDEAL_SENSORS["motor"]},
            "control": {"rate_hz": 50.0, "deadline_margin_s": 0.012},
            "virtual": {"plant": "pinned"},
        }
    )


def _backend(channel: str, **kwargs) -> HwBackend:
    return HwBackend(_pinned_config(channel), **kwargs)


def test_prestart_refuses_a_swinging_robot(rig):
    make, _ = rig
    swinging = InitialCondition(fixed_point=None, x=(0.1, 0.0, 0.3, 0.0))
    device = make(initial=swinging)
    backend = _backend(device.channel, imu=VirtualImu(device))
    with pytest.raises(SafetyStop, match=r"pre-start check: IMU rate 0\.3\d* rad/s RMS over"):
        backend.reset(swinging)
    backend.close()


def test_prestart_refuses_a_pose_far_from_the_first_node(rig):
    make, _ = rig
    device = make(initial=InitialCondition(fixed_point=FixedPoint.F))
    backend = _backend(device.channel, imu=VirtualImu(device))
    with pytest.raises(SafetyStop, match=r"pre-start check: elbow at .* the first node expects"):
        backend.reset(InitialCondition(fixed_point=FixedPoint.B))
    backend.close()


def test_prestart_refuses_a_wrong_tilt(rig):
    """Elbow right, but the arm hangs turned: caught by the IMU's gravity direction."""
    make, _ = rig
    q_b = fixed_point_q(PinnedPlant().robot.pinned(), FixedPoint.B, Ladder.uniform(), 1)
    turned = InitialCondition(fixed_point=None, x=(q_b[0] + 0.6, q_b[1], 0.0, 0.0))
    device = make(initial=turned)
    backend = _backend(device.channel, imu=VirtualImu(device))
    with pytest.raises(SafetyStop, match=r"pre-start check: IMU tilt is 0\.6\d* rad off"):
        backend.reset(InitialCondition(fixed_point=FixedPoint.B))
    backend.close()


def test_prestart_without_imu_or_motor():
    channel = _channel()
    backend = _backend(channel, imu=NoImu())
    with pytest.raises(SafetyStop, match=f"no reply from motor 1 on virtual {channel}"):
        backend.reset(InitialCondition(fixed_point=FixedPoint.B))
    backend.close()
    backend.close()  # twice is safe


def test_prestart_without_imu(rig):
    make, _ = rig
    device = make()
    backend = _backend(device.channel, imu=NoImu())
    with pytest.raises(SafetyStop, match="pre-start check: no IMU reading"):
        backend.reset(InitialCondition(fixed_point=FixedPoint.B))
    backend.close()


def _shipped_virtual(start: dict | None = None, **control: float) -> HwConfig:
    """configs/virtual.yaml (the MuJoCo plant, its sensor noise, 300 Hz) on a fresh channel."""
    raw = yaml.safe_load(VIRTUAL_YAML.read_text())
    raw["bus"]["channel"] = _channel()
    raw["control"].update(control)
    raw["start"].update(start or {})
    if "deadline_margin_s" in control:  # the watchdog must outlast a period plus the margin
        raw["motor"]["watchdog_timeout_s"] = 2.0 * control["deadline_margin_s"]
    return parse_hw_config(raw, where=str(VIRTUAL_YAML))


FORWARD_LADDER = load_mission(resource_path("trees", "forward_5x.yaml")).ladder


def test_the_virtual_robot_at_rest_starts_on_every_seed():
    """Hanging at B, the scene's encoder and gyro noise (0.05 and 0.03 rad/s per sample, as
    large as the 0.05 rad/s rest limit) no longer refuse the start: seed 5's first sample
    read -0.066 rad/s and stopped ``acromonk run`` (issue 14). The window's RMS stays well
    under the bound, and the plant's clock ran through the window."""
    config = _shipped_virtual()
    backend, device = open_virtual(config, ladder=FORWARD_LADDER)
    bound = rest_bound_rad_s(config.imu.rest_rate_limit_rad_s, config.motor.velocity_noise_rad_s)
    try:
        for seed in range(10):
            backend.reset(InitialCondition(fixed_point=FixedPoint.B), seed)
            # the plant moved on through the 0.2 s window: fresh samples, not one held frame
            # (at least half of it, whatever the plant's lag on a busy machine)
            assert device.plant.steps * device.plant.spec.step_s >= 0.1
    finally:
        backend.close()
    assert bound == pytest.approx(0.0707, abs=1e-4)


def test_a_robot_swinging_on_its_bar_is_refused():
    """Released 0.2 rad from rest on its bar, the scene's robot swings through the window
    (the plant runs on its own clock from the reset): refused, the motor never commanded.
    The default 1 s of waiting: virtual.yaml waits 15 s, within which the scene's swing
    dies out (as a robot hung on its bar by hand settles) and the start is allowed."""
    config = _shipped_virtual(start={"rest_timeout_s": 1.0})
    swinging = InitialCondition(fixed_point=None, x=(0.2, 0.0, 0.0, 0.0))
    backend, device = open_virtual(config, ladder=FORWARD_LADDER)
    try:
        with pytest.raises(
            SafetyStop, match=r"pre-start check: IMU rate \d\.\d+ rad/s RMS"
        ) as info:
            backend.reset(swinging)
    finally:
        backend.close()
    rms_rad_s = float(info.value.reason.split()[4])
    # a 0.2 rad swing of a ~1.4 s pendulum moves at up to ~0.9 rad/s: far above the bound
    assert rms_rad_s > 2.0 * rest_bound_rad_s(0.05, 0.03)
    assert device.torque_commands == 0  # the motor was never commanded


def test_open_backend_with_the_mujoco_plant_holds_b():
    """The MuJoCo scene as the plant, in its own process: hanging at B with no torque for
    0.5 s, the robot stays there (the bars hold it; 0.02 rad is ten encoder noise sigmas).

    The plant's host, not the host's timing, is under test: lenient monitors. (Before the
    plant had its own process, every reply waited for the device thread to step the scene
    first, and a busy machine missed the 12 ms margin this test had: issue 14's TimeoutError,
    on MuJoCo 4.0.1 as on 4.1.0.)"""
    config = _shipped_virtual(deadline_margin_s=0.5)
    backend = open_backend(config)
    try:
        first = backend.reset(InitialCondition(fixed_point=FixedPoint.B))
        for _ in range(150):
            backend.apply(0.0)
            backend.step()
        last = backend.read()
    finally:
        backend.close()
    assert last.valid and last.elbow_pos_rad == pytest.approx(first.elbow_pos_rad, abs=0.02)


def test_the_loop_never_waits_for_the_plant():
    """With the plant's process frozen (SIGSTOP), every command is still answered at once
    (with the last reading); let go, the plant catches up with its own clock."""
    config = _shipped_virtual(deadline_margin_s=0.5)
    backend, device = open_virtual(config, ladder=FORWARD_LADDER)
    try:
        backend.reset(InitialCondition(fixed_point=FixedPoint.B))
        pid = device.plant.pid
        os.kill(pid, signal.SIGSTOP)
        try:
            frozen = device.plant.steps
            for _ in range(30):
                backend.apply(0.5)
                backend.step()
            assert device.plant.steps == frozen  # no physics happened, yet every tick ran
        finally:
            os.kill(pid, signal.SIGCONT)
        released_s = time.monotonic()
        time.sleep(0.3)
        backend.apply(0.0)
        backend.step()
    finally:
        backend.close()
    # its clock ran on while it was stopped: now it is at the wall time, not 30 steps behind
    expected = (released_s - device.plant.clock_start_s) / device.plant.spec.step_s
    assert device.plant.steps >= expected
    assert backend.failure is None


def test_the_mission_ladder_places_the_plant_and_the_prestart_pose():
    """B on a 0.30 m ladder: the plant hangs there and the pre-start check expects it."""
    ladder = Ladder((0.0, 0.30, 0.60))
    backend = open_backend(_pinned_config(_channel()), ladder=ladder)
    try:
        frame = backend.reset(InitialCondition(fixed_point=FixedPoint.B, support_bar=1))
    finally:
        backend.close()
    q_b = fixed_point_q(backend.robot.pinned(), FixedPoint.B, ladder, 1)
    assert frame.elbow_pos_rad == pytest.approx(q_b[1], abs=1e-6)
    q_paper = fixed_point_q(backend.robot.pinned(), FixedPoint.B, Ladder.uniform(), 1)
    assert abs(q_b[1] - q_paper[1]) > 0.1  # a different pose than on the paper's ladder
