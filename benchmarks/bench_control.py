"""Per-call cost of each controller's torque() and TVLQR's set-up per plan; prints a table.

Run: .venv/bin/python benchmarks/bench_control.py [--calls N]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from acromonk_bt.commands.common import print_table
from acromonk_bt.control import schedule
from acromonk_bt.control.plans import load_plan
from acromonk_bt.control.registry import make_controller
from acromonk_bt.control.tvlqr import TVLQRController, TVLQRWeights, compute_gains
from acromonk_bt.model import RobotModel, Support

TARGET_MEDIAN_US = 20.0


def time_torque(controller, plan, n_calls: int, seed: int = 0) -> np.ndarray:
    """Microseconds per torque() call at random times near the plan, states near it."""
    rng = np.random.default_rng(seed)
    times = rng.uniform(0.0, plan.duration_s, n_calls)
    states = [plan.state(t) + rng.normal(0.0, 0.05, 4) for t in times]
    controller.reset(plan)
    samples = np.empty(n_calls)
    for i, (t, x) in enumerate(zip(times, states, strict=True)):
        start = time.perf_counter()
        controller.torque(float(t), x)
        samples[i] = time.perf_counter() - start
    return samples * 1e6


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=20000)
    parser.add_argument("--setups", type=int, default=3)
    args = parser.parse_args()
    robot = RobotModel()

    rows = []
    for support in Support:
        plan = load_plan("BF", support)
        controllers = {
            "pd": make_controller("pd", robot, support),
            "tvlqr": make_controller("tvlqr", robot, support),
            "tvlqr + closest point (0.1 s)": TVLQRController(
                robot.pinned(support), closest_point_window_s=0.1
            ),
            "feedforward": make_controller("feedforward", robot, support),
        }
        for name, controller in controllers.items():
            us = time_torque(controller, plan, args.calls)
            median = float(np.median(us))
            rows.append(
                [
                    support.value,
                    name,
                    f"{median:.2f}",
                    f"{np.percentile(us, 99):.2f}",
                    "yes" if median <= TARGET_MEDIAN_US else "NO",
                ]
            )
    print(f"torque() per call, {args.calls} calls each (target median <= {TARGET_MEDIAN_US} us)")
    print_table(["support", "controller", "median us", "p99 us", "meets target"], rows)

    rows = []
    for support in Support:
        plan = load_plan("BF", support)
        model = robot.pinned(support)
        setups = []
        for _ in range(args.setups):
            schedule._SAMPLED.clear()  # cold: include sampling the plan on the gain grid
            setups.append(compute_gains(model, plan, TVLQRWeights()).setup_time_s)
        cached = TVLQRController(model)
        cached.reset(plan)
        start = time.perf_counter()
        cached.reset(plan)
        reset_ms = (time.perf_counter() - start) * 1e3
        rows.append(
            [
                support.value,
                f"{plan.duration_s:.3f}",
                f"{np.median(setups) * 1e3:.1f}",
                f"{reset_ms:.2f}",
            ]
        )
    print()
    print(f"TVLQR set-up per BF plan (median of {args.setups}; 1 ms gain grid)")
    print_table(["support", "plan s", "gains ms (cold)", "reset ms (warm)"], rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
