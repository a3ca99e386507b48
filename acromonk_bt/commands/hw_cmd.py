"""``acromonk hw check|zero``: the motor and the IMU, moving nothing.

Missions fly with ``acromonk run --backend hw --hw-config PATH`` (``configs/virtual.yaml``
runs the real protocol against a simulated moteus).
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np
from moteus.protocol import Mode, Register

from acromonk_bt.backend import SensorFrame
from acromonk_bt.commands.common import add_model_argument, print_table
from acromonk_bt.estimation.imu import ImuPassThrough
from acromonk_bt.hw import SafetyStop, load_hw_config, open_backend
from acromonk_bt.hw.backend import HwBackend
from acromonk_bt.hw.motor import fault_name
from acromonk_bt.hw.safety import check_at_rest, check_estop
from acromonk_bt.model import RobotModel

EXIT_OK, EXIT_FAILURE = 0, 1


def register(sub: argparse._SubParsersAction, help_text: str) -> None:
    hw = sub.add_parser("hw", help=help_text)
    hw_sub = hw.add_subparsers(dest="hw_command", metavar="SUBCOMMAND", required=True)
    check = hw_sub.add_parser("check", help="connect, print motor and IMU status, move nothing")
    zero = hw_sub.add_parser(
        "zero", help="make the present elbow angle read zero (at rest; until the moteus powers off)"
    )
    for parser in (check, zero):
        parser.add_argument(
            "--hw-config", type=Path, required=True, metavar="PATH", help="hardware YAML"
        )
        add_model_argument(parser)
    check.set_defaults(func=run_check)
    zero.set_defaults(func=run_zero)


def _open(args: argparse.Namespace) -> tuple[HwBackend, RobotModel]:
    config = load_hw_config(args.hw_config)
    robot = RobotModel(args.model)
    return open_backend(config, model=robot), robot


def _fail(command: str, reason: str) -> int:
    print(f"acromonk: hw {command}: {reason}", file=sys.stderr)
    return EXIT_FAILURE


def run_check(args: argparse.Namespace) -> int:
    backend, robot = _open(args)
    try:
        values, imu = backend.query()
    finally:
        backend.close()
    motor_id = backend.config.motor.id
    if not values:
        return _fail("check", f"no reply from motor {motor_id} on {backend.bus_name}")
    conv = backend.convention
    mode = int(values.get(Register.MODE, -1))
    fault = int(values.get(Register.FAULT, 0))
    print(f"motor {motor_id} on {backend.bus_name}")
    print_table(
        [
            "mode",
            "elbow (rad)",
            "elbow rate (rad/s)",
            "torque (N m)",
            "supply (V)",
            "temp (C)",
            "fault",
        ],
        [
            [
                Mode(mode).name if mode in Mode._value2member_map_ else str(mode),
                f"{conv.elbow_rad(values.get(Register.POSITION, math.nan)):+.4f}",
                f"{conv.elbow_rad_s(values.get(Register.VELOCITY, math.nan)):+.4f}",
                f"{conv.elbow_nm(values.get(Register.TORQUE, math.nan)):+.3f}",
                f"{values.get(Register.VOLTAGE, math.nan):.1f}",
                f"{values.get(Register.TEMPERATURE, math.nan):.0f}",
                fault_name(fault) if fault else "none",
            ]
        ],
    )
    if imu is None:
        print(f"IMU ({backend.config.imu.source}): no reading")
    else:
        frame = SensorFrame(0.0, 0.0, 0.0, 0.0, *imu.frame_vectors())
        theta, omega = ImuPassThrough(robot).link_2_angle(frame)
        print(f"IMU ({backend.config.imu.source})")
        print_table(
            ["link_2 angle (rad)", "link_2 rate (rad/s)", "|gyro| max (rad/s)", "|accel| (m/s^2)"],
            [
                [
                    f"{theta:+.4f}",
                    f"{omega:+.4f}",
                    f"{np.max(np.abs(imu.gyro_rad_s)):.4f}",
                    f"{np.linalg.norm(imu.accel_m_s2):.3f}",
                ]
            ],
        )
    estop = backend.config.estop
    estop_problem = None
    if estop.source == "moteus_aux":
        try:
            check_estop(values, estop.aux_port, estop.pin, estop.pressed_level)
            print(f"e-stop (moteus aux{estop.aux_port} pin {estop.pin}): released")
        except SafetyStop as stop:
            estop_problem = stop.reason
            print(f"e-stop (moteus aux{estop.aux_port} pin {estop.pin}): {stop.reason}")
    else:
        print("e-stop: none configured")
    if fault:
        return _fail("check", f"motor {motor_id} reports fault {fault_name(fault)}")
    if estop_problem is not None:
        return _fail("check", estop_problem)
    if imu is None and backend.config.imu.source != "none":
        return _fail("check", f"no IMU reading (imu.source = {backend.config.imu.source})")
    return EXIT_OK


def run_zero(args: argparse.Namespace) -> int:
    backend, _ = _open(args)
    config = backend.config
    try:
        # the pre-start check's window: start.rest_window_s of queries, one per period
        count = max(1, round(config.start.rest_window_s * config.control.rate_hz))
        gyro, elbow_rate = [], []
        for _ in range(count):
            values, imu = backend.query()
            if not values:
                return _fail("zero", f"no reply from motor {config.motor.id}")
            gyro.append(imu.gyro_rad_s if imu is not None else np.zeros(3))
            elbow_rate.append(
                backend.convention.elbow_rad_s(values.get(Register.VELOCITY, math.nan))
            )
            time.sleep(config.control.period_s)
        check_at_rest(
            np.array(gyro),
            np.array(elbow_rate),
            config.imu.rest_rate_limit_rad_s,
            config.imu.gyro_noise_rad_s,
            config.motor.velocity_noise_rad_s,
            count * config.control.period_s,
        )
        old_rad = backend.set_zero()
        new_values, _ = backend.query()
    except SafetyStop as stop:
        return _fail("zero", stop.reason.replace("pre-start check: ", ""))
    finally:
        backend.close()
    new_rad = backend.convention.elbow_rad(new_values.get(Register.POSITION, math.nan))
    print(f"elbow zeroed: read {old_rad:+.4f} rad, now {new_rad:+.4f} rad")
    return EXIT_OK
