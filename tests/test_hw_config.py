"""The hardware config: shipped files load, bad ones are refused in one line naming the key."""

from __future__ import annotations

from pathlib import Path

import pytest

from acromonk_bt.errors import UsageError
from acromonk_bt.hw.config import load_hw_config, parse_hw_config

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
VIRTUAL = {
    "bus": {"interface": "virtual", "channel": "x"},
    "imu": {"source": "virtual"},
    "virtual": {"plant": "pinned"},
}


@pytest.mark.parametrize("name", ["virtual.yaml", "robot.yaml", "fdcanusb.yaml"])
def test_shipped_configs_load(name):
    config = load_hw_config(CONFIGS / name)
    assert config.control.period_s == pytest.approx(1.0 / 300.0)
    assert config.motor.torque_limit_nm == 3.5
    assert config.is_virtual == (name == "virtual.yaml")


def _error(raw: dict) -> str:
    with pytest.raises(UsageError) as info:
        parse_hw_config(raw, where="cfg.yaml")
    text = str(info.value)
    assert "\n" not in text and text.startswith("cfg.yaml: ")
    return text


@pytest.mark.parametrize(
    ("raw", "expected"),
    [
        ({"motr": {}}, "unknown section motr"),
        ({**VIRTUAL, "motor": {"idd": 1}}, "unknown key motor.idd"),
        ({**VIRTUAL, "motor": {"id": 0}}, "motor.id = 0 is out of range"),
        ({**VIRTUAL, "motor": {"id": "one"}}, "motor.id = 'one' is not an integer"),
        ({**VIRTUAL, "motor": {"direction": 2}}, "motor.direction = 2"),
        ({**VIRTUAL, "motor": {"torque_limit_nm": float("nan")}}, "is not a number"),
        ({**VIRTUAL, "motor": {"torque_limit_nm": 5.0, "abort_torque_nm": 4.0}}, "is below"),
        ({**VIRTUAL, "motor": {"watchdog_timeout_s": 0.004}}, "(two control periods, and one"),
        ({**VIRTUAL, "control": {"deadline_margin_s": 0.03}}, "one period plus the deadline"),
        ({**VIRTUAL, "bus": {"transport": "usb"}}, "bus.transport = 'usb' is not known"),
        ({**VIRTUAL, "imu": {"source": "pi3hat"}}, "imu.source = pi3hat needs"),
        ({**VIRTUAL, "imu": {"mounting_rpy_deg": [0, 0]}}, "imu.mounting_rpy_deg"),
        ({"bus": {"interface": "virtual"}, "imu": {"source": "none"}}, "needs a virtual section"),
        ({"imu": {"source": "none"}, "virtual": {"plant": "pinned"}}, "needs bus.interface"),
        ({**VIRTUAL, "virtual": {"plant": "gazebo"}}, "virtual.plant = 'gazebo'"),
        # 0.05 rad/s of noise against the 0.05 rad/s limit needs 32 samples: 0.107 s at 300 Hz
        (
            {**VIRTUAL, "start": {"rest_window_s": 0.05}},
            "start.rest_window_s = 0.05 is too short for 0.05 rad/s of rate noise against "
            "imu.rest_rate_limit_rad_s = 0.05: a robot at rest would be refused "
            "(hint: use at least 0.11 s)",
        ),
        (
            {**VIRTUAL, "start": {"rest_timeout_s": 0.1}},
            "start.rest_timeout_s = 0.1 is shorter than start.rest_window_s = 0.2",
        ),
        ({**VIRTUAL, "control": {"realtime_priority": 120}}, "realtime_priority = 120 is out"),
        ({**VIRTUAL, "imu": {"gyro_noise_rad_s": -0.1}}, "gyro_noise_rad_s = -0.1 is out"),
        # YAML 1.1 reads 300e0 (no dot) as text: the hint says how to write it as a number
        (
            {**VIRTUAL, "control": {"rate_hz": "300e0"}},
            "control.rate_hz = '300e0' is not a number (hint: YAML reads 300e0 as text; "
            "write 3.0e+02)",
        ),
        ({**VIRTUAL, "control": {"rate_hz": "300"}}, "(hint: unquote it)"),
    ],
)
def test_bad_values_are_refused_with_the_key(raw, expected):
    assert expected in _error(raw)


def test_file_errors(tmp_path):
    with pytest.raises(UsageError, match="no such hardware config"):
        load_hw_config(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("bus:\n  channel: [unclosed\n")
    with pytest.raises(UsageError, match=r"bad\.yaml:\d+: YAML error"):
        load_hw_config(bad)
    listing = tmp_path / "list.yaml"
    listing.write_text("- 1\n- 2\n")
    with pytest.raises(UsageError, match="not a YAML mapping"):
        load_hw_config(listing)
