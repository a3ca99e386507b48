"""Speed of the MuJoCo scene and of SimBackend, hooks in contact: steps/s and real-time factor.

Run: ``.venv/bin/python benchmarks/bench_sim.py``. Target (issue 3): >= 50x real time at
>= 1 kHz physics with contacts, sensors and backend overhead included.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import mujoco
import numpy as np

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.model import Support
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import Scene
from acromonk_bt.sim.sensors import ChannelNoise, SensorConfig

SIM_SECONDS = 20.0
TARGET_RTF = 50.0


def _swing_torque(t: float, elbow_rad: float, elbow_rad_s: float) -> float:
    """PD on a 1 rad elbow swing: the robot pumps while hanging, hook seated throughout."""
    reference = 0.9 * math.sin(2.5 * t) + 0.4 * math.sin(6.0 * t)
    return 4.0 * (reference - elbow_rad) - 0.2 * elbow_rad_s


def bench_raw(swing: bool) -> tuple[float, float, float]:
    """Bare ``mj_step`` on the scene, the torque set every 4 steps."""
    scene = Scene()
    m, d = scene.model, scene.new_data()
    x0 = np.array([0.3, 0.0, 0.0, 0.0])
    scene.set_pinned_state(d, x0, Support.HOOK_1, scene.ladder.bar_yz(2))
    elbow_q, elbow_v = scene.qpos_adr["elbow"], scene.dof_adr["elbow"]
    n = round(SIM_SECONDS / m.opt.timestep)
    start = time.perf_counter()
    for _ in range(0, n, 4):
        if swing:
            d.ctrl[0] = _swing_torque(d.time, d.qpos[elbow_q], d.qvel[elbow_v])
        mujoco.mj_step(m, d, 4)
    wall = time.perf_counter() - start
    return n / wall, SIM_SECONDS / wall, 1.0 / m.opt.timestep


def bench_backend(swing: bool, noisy: bool) -> tuple[float, float, float]:
    """SimBackend at 300 Hz control: sensors, hook damping, ground-truth-free stepping."""
    sensors = SensorConfig()
    if noisy:
        sensors = SensorConfig(
            elbow_pos_rad=ChannelNoise(std=1e-3),
            elbow_vel_rad_s=ChannelNoise(std=0.02),
            imu_gyro_rad_s=ChannelNoise(std=0.01, bias=0.002),
            imu_accel_m_s2=ChannelNoise(std=0.05),
        )
    backend = SimBackend(SimConfig(sensors=sensors))
    backend.reset(InitialCondition(fixed_point=None, support_bar=2, x=(0.3, 0.0, 0.0, 0.0)))
    ticks = round(SIM_SECONDS / backend.control_period_s)
    start = time.perf_counter()
    for _ in range(ticks):
        if swing:
            frame = backend.read()
            backend.apply(_swing_torque(frame.time_s, frame.elbow_pos_rad, frame.elbow_vel_rad_s))
        backend.step()
    wall = time.perf_counter() - start
    assert backend.ground_truth().seated_bar[Support.HOOK_1] == 2, "the hook came off"
    steps = ticks * backend.substeps
    return steps / wall, SIM_SECONDS / wall, 1.0 / backend.model.opt.timestep


def bench_double_support() -> tuple[float, float, float]:
    """SimBackend resting in B: two hooks, more contacts."""
    backend = SimBackend()
    backend.reset(InitialCondition(fixed_point=FixedPoint.B, support_bar=2))
    ticks = round(SIM_SECONDS / backend.control_period_s)
    start = time.perf_counter()
    for _ in range(ticks):
        backend.step()
    wall = time.perf_counter() - start
    return ticks * backend.substeps / wall, SIM_SECONDS / wall, 1.0 / backend.model.opt.timestep


def main() -> None:
    cases: list[tuple[str, Callable[[], tuple[float, float, float]]]] = [
        ("raw mj_step, hanging", lambda: bench_raw(swing=False)),
        ("raw mj_step, swinging", lambda: bench_raw(swing=True)),
        ("SimBackend 300 Hz, hanging", lambda: bench_backend(swing=False, noisy=False)),
        ("SimBackend 300 Hz, swinging", lambda: bench_backend(swing=True, noisy=False)),
        ("SimBackend 300 Hz, swinging, noisy sensors", lambda: bench_backend(True, True)),
        ("SimBackend 300 Hz, double support (B)", bench_double_support),
    ]
    print(f"{SIM_SECONDS:.0f} s of simulated time per case, hooks in contact throughout")
    print(f"{'case':<44} {'physics Hz':>10} {'steps/s':>10} {'x real time':>12}")
    slowest = math.inf
    for name, run in cases:
        steps_per_s, rtf, physics_hz = run()
        if name.startswith("SimBackend"):
            slowest = min(slowest, rtf)
        print(f"{name:<44} {physics_hz:>10.0f} {steps_per_s:>10.0f} {rtf:>12.1f}")
    verdict = "meets" if slowest >= TARGET_RTF else "MISSES"
    print(f"slowest backend case: {slowest:.1f}x real time, {verdict} the {TARGET_RTF:.0f}x target")


if __name__ == "__main__":
    main()
