"""A mission in the simulation with the virtual robot's actuation delay: the fast stand-in
for ``acromonk run --backend hw --hw-config configs/virtual.yaml``.

The virtual robot's torque lands one control period after the reading it was computed from
(configs/README.md, "One period of actuation delay"), and its motor stops at a measured
elbow rate over ``motor.velocity_limit_rad_s``. Here the MuJoCo scene flies the mission with
``ActuatorConfig(latency_s = periods / rate)``, the hardware config's encoder-rate and gyro
noise, and the same elbow-rate stop on the measured rate, in a fraction of real time and
without the CAN bus's deadlines: a control failure shows here, a timing one does not. Per
flight: completed, duration, elbow work, largest commanded torque, largest measured elbow
rate, and what ended it.

Run: ``.venv/bin/python benchmarks/bench_latency.py --tree trees/forward_5x.yaml``
(pd and tvlqr, seeds 0-9, one period: ~3 min); ``--periods 0`` for the undelayed loop.
"""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
os.environ.setdefault("MUJOCO_GL", "disable")

import numpy as np  # noqa: E402
from bench_virtual_load import parse_seeds  # noqa: E402  (this folder: the same --seeds syntax)

from acromonk_bt.backend import BackendStop  # noqa: E402
from acromonk_bt.behaviors.loader import load_mission  # noqa: E402
from acromonk_bt.commands.common import print_table  # noqa: E402
from acromonk_bt.estimation.ekf import ImuEncoderEkf  # noqa: E402
from acromonk_bt.hw import load_hw_config  # noqa: E402
from acromonk_bt.ladder import Ladder  # noqa: E402
from acromonk_bt.model import RobotModel  # noqa: E402
from acromonk_bt.runner import Runner  # noqa: E402
from acromonk_bt.sim.backend import ActuatorConfig, SimBackend, SimConfig  # noqa: E402
from acromonk_bt.sim.scene import SceneConfig  # noqa: E402
from acromonk_bt.sim.sensors import ChannelNoise, realistic_sensors  # noqa: E402
from acromonk_bt.sim.wrappers import BackendWrapper  # noqa: E402


class ElbowRateStop(BackendWrapper):
    """The hardware backend's elbow-rate check on every reading: over the limit, stop."""

    def __init__(self, backend: SimBackend, limit_rad_s: float) -> None:
        super().__init__(backend)
        self.limit_rad_s = limit_rad_s

    def step(self) -> None:
        self.backend.step()
        rate = self.backend.read().elbow_vel_rad_s
        if not abs(rate) <= self.limit_rad_s:
            raise BackendStop(
                f"elbow rate {rate:+.2f} rad/s exceeds the limit {self.limit_rad_s:.2f} rad/s"
            )


def delayed_backend(
    hw_config: Path, ladder: Ladder, periods: float, seed: int, torque_noise_std_nm: float = 0.0
) -> tuple[SimBackend, ElbowRateStop]:
    """The scene as the virtual robot flies it: ``periods`` of actuation delay at the hardware
    config's rate, its encoder-rate and gyro noise, its elbow-rate stop; the bare scene
    (for ground truth) and the stopping backend a runner flies."""
    config = load_hw_config(hw_config)
    sensors = replace(
        realistic_sensors(),
        elbow_vel_rad_s=ChannelNoise(std=config.motor.velocity_noise_rad_s),
        imu_gyro_rad_s=ChannelNoise(std=config.imu.gyro_noise_rad_s),
    )
    rate_hz = config.control.rate_hz
    actuator = ActuatorConfig(latency_s=periods / rate_hz, torque_noise_std_nm=torque_noise_std_nm)
    sim = SimBackend(
        SimConfig(
            scene=SceneConfig(ladder=ladder),
            control_rate_hz=rate_hz,
            actuator=actuator,
            sensors=sensors,
            seed=seed,
        )
    )
    return sim, ElbowRateStop(sim, config.motor.velocity_limit_rad_s)


def fly(tree: Path, controller: str, seed: int, periods: float, hw_config: Path) -> list[str]:
    mission = load_mission(tree, params={"controller": controller})
    _, backend = delayed_backend(hw_config, mission.ladder, periods, seed)
    estimator = ImuEncoderEkf(RobotModel(damping=True))
    result = Runner(mission, backend, estimator, RobotModel()).run(seed=seed)
    n = result.log.n
    assert result.totals is not None
    return [
        controller,
        str(seed),
        "yes" if result.success else "no",
        f"{result.duration_s:.2f}",
        f"{result.totals.energy_j:.2f}",
        f"{np.max(np.abs(result.log.u_cmd_nm[:n])):.2f}",
        f"{np.max(np.abs(result.log.elbow_vel_rad_s[:n])):.1f}",
        str(result.recoveries),
        "" if result.success else result.message[:90],
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tree", type=Path, default=ROOT / "trees" / "forward_5x.yaml")
    parser.add_argument("--controllers", default="pd,tvlqr")
    parser.add_argument("--seeds", default="0-9")
    parser.add_argument("--periods", type=float, default=1.0, help="actuation delay, periods")
    parser.add_argument("--hw-config", type=Path, default=ROOT / "configs" / "virtual.yaml")
    args = parser.parse_args()
    rows = [
        fly(args.tree, controller, seed, args.periods, args.hw_config)
        for controller in args.controllers.split(",")
        for seed in parse_seeds(args.seeds)
    ]
    print(f"{args.tree.name}, {args.periods:g} period(s) of actuation delay")
    header = ["controller", "seed", "completed", "duration s", "energy J", "max |u| N m"]
    header += ["max |dq2| rad/s", "recoveries", "why not"]
    print_table(header, rows)
    for controller in args.controllers.split(","):
        done = sum(r[2] == "yes" for r in rows if r[0] == controller)
        print(f"{controller}: {done}/{sum(r[0] == controller for r in rows)} completed")


if __name__ == "__main__":
    main()
