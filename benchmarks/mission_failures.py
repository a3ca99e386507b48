"""Why the failed trials of a bench campaign failed: each one flown again from its row (a
trial is a pure function of scenario, controller and seed) and read, one line a trial:
the first swing whose landing was not caught (which of the mission's BFs, or a recovery),
the recoveries, the bar the tree ended on, the hooks seated in the ground truth (FELL: none
on or touching a bar), and when a push came, in which swing.

Run: .venv/bin/python benchmarks/mission_failures.py bench/<timestamp>/results.csv [...]
(the default scene: a campaign flown with --scene or --scene-params is not re-created.)
Not a ``bench_*.py``: it re-flies trials, ~4 s of CPU each on a five-bar mission.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from acromonk_bt.eval.campaign import read_results  # noqa: E402
from acromonk_bt.eval.scenarios import (  # noqa: E402
    Scenario,
    default_scenarios,
    on_mission,
)
from acromonk_bt.eval.trial import Flight, Trial, fly  # noqa: E402


def scenario_of(row: dict) -> Scenario:
    """The scenario a row was flown in: the campaign's own, or one moved onto a mission."""
    by_name = {s.name: s for s in default_scenarios()}
    own = by_name.get(row["scenario"], by_name["nominal_bf"])
    return own if own.mission == row["mission"] else on_mission(own, row["mission"])


def describe(flight: Flight) -> str:
    """One line: where the flight went wrong."""
    result, truth = flight.result, flight.truth
    swings = result.swings
    missed = next((i for i, w in enumerate(swings) if not w.caught), None)
    if missed is None:
        where = "every landing caught"
    else:
        w = swings[missed]
        nth = sum(1 for x in swings[: missed + 1] if x.behavior == "BF" and not x.recovery)
        kind = f"{w.behavior} recovery" if w.recovery else f"{w.behavior} {nth}"
        where = f"first miss: {kind} ({w.start_time_s:.1f}-{w.end_time_s:.1f} s)"
    seated = {hook.value: bar for hook, bar in truth.seated_bar.items()}
    fell = all(b is None for b in seated.values()) and not any(truth.touching_bars.values())
    push = ""
    if flight.push_at_s is not None:
        at = flight.push_at_s
        inside = [
            i
            for i, w in enumerate(swings)
            if w.start_time_s <= at <= (w.end_time_s if math.isfinite(w.end_time_s) else math.inf)
        ]
        push = f"; push at {at:.1f} s " + (
            f"in swing {inside[0]} ({swings[inside[0]].behavior})" if inside else "between swings"
        )
    return (
        f"{where}; recoveries {result.recoveries}; tree's bar {result.final_bar}; seated "
        f"{seated}{' FELL' if fell else ''}{push}"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("results", nargs="+", type=Path, help="results.csv of acromonk bench")
    args = parser.parse_args()
    rows = [r for path in args.results for r in read_results(path) if not r["success"]]
    rows.sort(key=lambda r: (r["mission"], r["scenario"], r["controller"], r["seed"]))
    for row in rows:
        flight = fly(Trial(scenario_of(row), row["controller"], row["seed"]))
        print(
            f"{row['mission']} {row['scenario']} {row['controller']} seed {row['seed']}: "
            f"{describe(flight)} | {row['message'][:70]}",
            flush=True,
        )


if __name__ == "__main__":
    main()
