"""Speed of the Monte Carlo campaign: trials per minute, serial and on all cores.

Run: ``.venv/bin/python benchmarks/bench_campaign.py [--trials N]``. Target (issue 9):
``acromonk bench --trials 20`` (750 trials) within 15 minutes on this machine, i.e.
>= 50 trials/min on all cores. Trials are single BF missions with sensor noise (seeded),
flown to their 8 s timeout when they do not succeed: the campaign's typical trial.
"""

from __future__ import annotations

import argparse
import logging
import os
import tempfile
import time
from pathlib import Path

from acromonk_bt.commands.common import print_table
from acromonk_bt.eval.campaign import run_campaign
from acromonk_bt.eval.scenarios import default_scenarios
from acromonk_bt.eval.trial import Trial

TARGET_TRIALS_PER_MIN = 750 / 15.0


def bench(executor: str, jobs: int, trials: list[Trial]) -> tuple[float, float, float]:
    """Wall time, trials/min and simulated seconds per wall second for one executor."""
    with tempfile.TemporaryDirectory() as tmp:
        began = time.perf_counter()
        outcome = run_campaign(trials, Path(tmp) / "results.csv", executor=executor, jobs=jobs)
        wall = time.perf_counter() - began
    sim_s = sum(row["duration_s"] for row in outcome.rows)
    return wall, 60.0 * len(outcome.rows) / wall, sim_s / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--trials", type=int, default=12, help="trials per executor (12)")
    args = parser.parse_args()
    logging.getLogger("acromonk_bt").setLevel(logging.ERROR)
    scenario = next(s for s in default_scenarios() if s.name == "sensor_noise")
    controllers = ("pd", "tvlqr")
    trials = [Trial(scenario, controllers[k % 2], k) for k in range(args.trials)]
    cores = os.cpu_count() or 1
    rows = []
    for executor, jobs in (("serial", 1), ("process", cores)):
        wall, per_min, rtf = bench(executor, jobs, trials)
        rows.append(
            [
                f"{executor} x{jobs}",
                str(len(trials)),
                f"{wall:.1f}",
                f"{per_min:.0f}",
                f"{rtf:.1f}",
                "-"
                if executor == "serial"
                else ("yes" if per_min >= TARGET_TRIALS_PER_MIN else "NO"),
            ]
        )
    print(f"campaign speed on {cores} cores; target >= {TARGET_TRIALS_PER_MIN:.0f} trials/min")
    print_table(["executor", "trials", "wall s", "trials/min", "sim s per s", "meets"], rows)


if __name__ == "__main__":
    main()
