"""The runner's tick without physics (estimator + tree + controller + safety clamp), with the
forward_5x tree; prints median / p99 / max per phase and controller.

The states come from the MuJoCo scene running the mission, but only ``Runner.tick`` is
timed: the backend's step and read are outside the measurement.

Run: .venv/bin/python benchmarks/bench_tick.py [--max-time S]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.commands.common import print_table
from acromonk_bt.estimation import ImuPassThrough
from acromonk_bt.model import RobotModel
from acromonk_bt.resources import resource_path
from acromonk_bt.runner import Runner
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig

TARGET_MEDIAN_US = 200.0  # issue 6; the paper's loop ran at 300 Hz (3.3 ms) on a Pi 4


def time_ticks(controller: str, max_time_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Microseconds per tick and, per tick, whether a swing was running."""
    model = RobotModel()
    mission = load_mission(resource_path("trees", "forward_5x.yaml"), {"controller": controller})
    backend = SimBackend(SimConfig(scene=SceneConfig(ladder=mission.ladder)))
    runner = Runner(mission, backend, ImuPassThrough(model), model, max_time_s=max_time_s)
    samples = np.empty(runner.max_ticks)
    count = [0]
    tick = runner.tick

    def timed(frame, u_prev_nm):
        start = time.perf_counter()
        out = tick(frame, u_prev_nm)
        samples[count[0]] = time.perf_counter() - start
        count[0] += 1
        return out

    runner.tick = timed
    result = runner.run(seed=0)
    n = count[0]
    swinging = result.log.swing[:n] >= 0
    return samples[:n] * 1e6, swinging


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-time", type=float, default=30.0, help="mission seconds per run")
    args = parser.parse_args()
    rows = []
    worst_median = 0.0
    for controller in ("pd", "tvlqr"):
        us, swinging = time_ticks(controller, args.max_time)
        for phase, mask in (
            ("all ticks", np.ones_like(swinging)),
            ("swings", swinging),
            ("release/catch/wait", ~swinging),
        ):
            if not mask.any():
                continue
            values = us[mask]
            median = float(np.median(values))
            if phase == "all ticks":
                worst_median = max(worst_median, median)
            rows.append(
                [
                    controller,
                    phase,
                    str(values.size),
                    f"{median:.1f}",
                    f"{np.percentile(values, 99):.1f}",
                    f"{values.max():.1f}",
                ]
            )
    print("Runner.tick (estimator + tree + controller + clamp), forward_5x tree, no physics")
    # p99 and max include the OS preempting this process on a loaded machine
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs")
    print_table(["controller", "phase", "ticks", "median us", "p99 us", "max us"], rows)
    verdict = "OK" if worst_median <= TARGET_MEDIAN_US else "ABOVE TARGET"
    print(f"target: median <= {TARGET_MEDIAN_US:.0f} us -> {verdict}")
    return 0 if worst_median <= TARGET_MEDIAN_US else 1


if __name__ == "__main__":
    raise SystemExit(main())
