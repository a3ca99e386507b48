"""Round-trip time of one CAN cycle over the virtual moteus, and the control rate it allows.

Each cycle is what the hardware backend does every tick: one torque command with a query
through ``moteus.Controller`` and python-can's virtual bus, answered by the virtual moteus
(pinned plant), plus the IMU read. Run: ``.venv/bin/python benchmarks/bench_can.py``.
"""

from __future__ import annotations

import argparse
import asyncio
import csv
import tempfile
import time
import uuid
from pathlib import Path

import moteus
import numpy as np

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.commands.common import print_table
from acromonk_bt.hw import SafetyStop, open_backend
from acromonk_bt.hw.config import parse_hw_config
from acromonk_bt.hw.motor import MotorConvention, make_torque_command
from acromonk_bt.hw.plant import PinnedPlant
from acromonk_bt.hw.plant_clock import LockstepPlant
from acromonk_bt.hw.virtual_moteus import VirtualMoteus

ROBOT_MARGIN_S = 0.002  # configs/robot.yaml's deadline margin


def _backend(rate_hz: float, log_path: Path):
    config = parse_hw_config(
        {
            "bus": {"interface": "virtual", "channel": f"bench-{uuid.uuid4().hex[:8]}"},
            # the pinned plant's sensors are ideal (a short pre-start window will do)
            "imu": {"source": "virtual", "gyro_noise_rad_s": 0.0},
            # a lenient monitor: measure every reply instead of stopping at the first late one
            "motor": {"watchdog_timeout_s": 0.2, "velocity_noise_rad_s": 0.0},
            "control": {"rate_hz": rate_hz, "deadline_margin_s": 0.05},
            "virtual": {"plant": "pinned"},
        },
        where="bench",
    )
    backend = open_backend(config, log_path=log_path)
    backend.reset(InitialCondition(fixed_point=FixedPoint.Z))
    return backend


def round_trips(cycles: int) -> np.ndarray:
    """Back-to-back cycles, no waiting: seconds per torque command and its reply."""
    channel = f"bench-{uuid.uuid4().hex[:8]}"
    # lockstep: every command steps the plant once, as every tick of a real-time run does
    device = VirtualMoteus(channel, LockstepPlant(PinnedPlant())).start()
    transport = moteus.Transport([moteus.PythonCanDevice(interface="virtual", channel=channel)])
    controller = moteus.Controller(id=1, transport=transport)
    convention = MotorConvention()

    async def run() -> list[float]:
        times = []
        for _ in range(cycles):
            start = time.perf_counter()
            command = make_torque_command(controller, convention, 0.0, 3.5, 0.05)
            results = await transport.cycle([command])
            times.append(time.perf_counter() - start)
            assert results, "no reply"
        await transport.cycle([controller.make_stop()])
        return times

    try:
        return np.array(asyncio.run(run()))
    finally:
        transport.close()
        device.close()


def at_rate(rate_hz: float, duration_s: float) -> tuple[np.ndarray, int, str]:
    """Run the backend at ``rate_hz``: (reply times from its tick log, ticks run, outcome)."""
    with tempfile.TemporaryDirectory() as folder:
        log_path = Path(folder) / "ticks.csv"
        backend = _backend(rate_hz, log_path)
        outcome, ticks = "ok", 0
        try:
            for tick in range(1, int(duration_s * rate_hz) + 1):
                backend.apply(0.0)
                backend.step()
                ticks = tick
        except SafetyStop as stop:
            outcome = stop.reason
        finally:
            backend.close()
        with log_path.open(newline="") as f:
            cycles = [float(r["cycle_s"]) for r in csv.DictReader(f) if r["cycle_s"]]
    return np.array(cycles[1:]), ticks, outcome


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cycles", type=int, default=2000)
    parser.add_argument("--duration-s", type=float, default=3.0)
    args = parser.parse_args()

    rtt = round_trips(args.cycles)
    ms = 1e3 * np.percentile(rtt, [50, 90, 99, 100])
    print(f"CAN round trip over the virtual bus, {args.cycles} back-to-back cycles")
    print_table(
        ["p50 (ms)", "p90 (ms)", "p99 (ms)", "max (ms)", "rate at p50 (Hz)", "rate at p99 (Hz)"],
        [[*(f"{v:.3f}" for v in ms), f"{1e3 / ms[0]:.0f}", f"{1e3 / ms[2]:.0f}"]],
    )
    print()
    print(f"The hardware backend at a fixed rate for {args.duration_s} s")
    rows = []
    for rate_hz in (100.0, 200.0, 300.0, 500.0, 1000.0):
        cycles, ticks, outcome = at_rate(rate_hz, args.duration_s)
        ms = 1e3 * np.percentile(cycles, [50, 99, 100])
        rows.append(
            [
                f"{rate_hz:.0f}",
                f"{1e3 / rate_hz:.2f}",
                *(f"{v:.3f}" for v in ms),
                str(int(np.sum(cycles > ROBOT_MARGIN_S))),
                str(int(np.sum(cycles > 1.0 / rate_hz))),
                str(ticks),
                outcome,
            ]
        )
    print_table(
        [
            "rate (Hz)",
            "period (ms)",
            "reply p50 (ms)",
            "reply p99 (ms)",
            "reply max (ms)",
            f"replies > {ROBOT_MARGIN_S * 1e3:.0f} ms",
            "replies > period",
            "ticks",
            "outcome",
        ],
        rows,
    )


if __name__ == "__main__":
    main()
