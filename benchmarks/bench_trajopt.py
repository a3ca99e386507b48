"""Trajectory optimization per behaviour and support: time, iterations, cost, T, peak |u|.

Next to the Drake DirectCollocation + SNOPT anchor (measured model, hook_1, the authors'
initial guesses) and, when ../shared/reference is present, the authors' stored solutions
(their cost evaluated as Drake does, from their knots). Costs everywhere: W T + trapezoid
of x'Qx + R u^2 over the 20 knots.

Run: .venv/bin/python benchmarks/bench_trajopt.py [--runs 5] [--behavior BF] [--support hook_1]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import numpy as np

from acromonk_bt.commands.common import print_table
from acromonk_bt.model import RobotModel, Support
from acromonk_bt.planning.collocation import SwingProblem, drake_cost
from acromonk_bt.planning.config import BEHAVIORS, TrajoptConfig, authors_config_path, load_config
from acromonk_bt.planning.planner import optimize
from acromonk_bt.trajectory import Trajectory

# Issue 4: Drake + SNOPT on this machine, hook_1: (T s, cost, solve time s).
SNOPT = {"BF": (1.910, 186.1, 0.9), "ZB": (2.409, 124.7, 2.4), "ZF": (3.011, 279.0, 3.8),
         "FB": (2.567, 77.9, 0.7)}  # fmt: skip
_REFERENCE = Path(__file__).resolve().parents[1].parent / "shared" / "reference"


def authors_plan(behavior: str, config: TrajoptConfig) -> tuple[float, float] | None:
    """(T, Drake-style cost) of the authors' stored solution, or None when it is absent."""
    root = Path(os.environ.get("ACROMONK_REFERENCE", _REFERENCE))
    path = root / "upstream" / "trajectories" / f"{behavior}_traj.csv"
    if not path.is_file():
        return None
    plan = Trajectory.from_upstream_csv(path)
    knots = np.linspace(0.0, plan.duration_s, config.n_knots)
    x = np.array([plan.state(t) for t in knots])
    u = np.array([plan.input(t) for t in knots])
    return plan.duration_s, drake_cost(config, knots, x, u)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--behavior", choices=BEHAVIORS, action="append")
    parser.add_argument("--support", choices=[s.value for s in Support], action="append")
    args = parser.parse_args()
    behaviors = args.behavior or list(BEHAVIORS)
    supports = [Support(s) for s in args.support] if args.support else list(Support)
    robot = RobotModel()
    rows = []
    for behavior in behaviors:
        config = load_config(authors_config_path(behavior))  # the anchor: the authors' N = 20
        authors = authors_plan(behavior, config)
        for support in supports:
            start = time.perf_counter()
            problem = SwingProblem(config, support, robot)
            build_s = time.perf_counter() - start
            results = [optimize(problem)[0] for _ in range(args.runs)]
            sol = results[-1]
            median_s = statistics.median(r.solve_time_s for r in results)
            anchor = SNOPT[behavior] if support is Support.HOOK_1 else None
            peak = float(np.max(np.abs(sol.trajectory().resampled(1000.0).u_nm)))
            rows.append(
                [
                    behavior,
                    support.value,
                    sol.status,
                    f"{median_s:.3f}",
                    f"{build_s:.2f}",
                    str(sol.iterations),
                    f"{sol.cost:.1f}",
                    f"{sol.duration_s:.3f}",
                    f"{peak:.3f}",
                    f"{anchor[2]:.1f}" if anchor else "-",
                    f"{median_s / anchor[2]:.2f}" if anchor else "-",
                    f"{anchor[1]:.1f} / {anchor[0]:.3f}" if anchor else "-",
                    f"{authors[1]:.1f} / {authors[0]:.3f}" if authors and anchor else "-",
                ]
            )
            print(f"{behavior} {support.value}: done", flush=True)
    print()
    print(f"median over {args.runs} runs of the default two-stage solve (all IPOPT calls)")
    print_table(
        [
            "B",
            "support",
            "IPOPT",
            "solve s",
            "build s",
            "iter",
            "cost",
            "T s",
            "peak |u| Nm",
            "SNOPT s",
            "time / SNOPT",
            "SNOPT cost / T",
            "authors' file cost / T",
        ],
        rows,
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
