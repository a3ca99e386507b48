"""The virtual robot flies shipped missions in real time, idle and beside CPU-bound processes.

Each flight is ``acromonk run --backend hw --hw-config configs/virtual.yaml --tree T --seed S
[--controller C]``, as a user types it (a process of its own, recording on), once on the
machine as it is ("idle") and once with ``--burners`` processes spinning on the CPU beside
it ("loaded", started and stopped here). Per flight: whether the mission completed, the
largest commanded torque, the ticks that started later than the robot's 2 ms deadline
margin (configs/robot.yaml; the virtual config stops at its own margin), the latest tick
start and CAN cycle, from the backend's tick log, and the machine's 1-minute load average
when the flight ended (on a shared machine "idle" is only as idle as the others let it be).
Beside the flights one process per CPU, pinned to it, only sleeps to 300 Hz ticks under
SCHED_FIFO one priority above the loop's: what they see is the machine's, not the loop's. A
stall they all see at once is the whole machine stopped (a virtual machine's host holding
every vCPU: on this one 10-30 ms, ending on the host's 100 ms throttling period, while a
neighbour writes to disk); each flight's largest such stall is its "machine stopped" column,
so a deadline stop of the machine's is told from one of the loop's.

Run: ``.venv/bin/python benchmarks/bench_virtual_load.py`` (forward_5x, pd and tvlqr, seeds
0-9, idle and loaded: about 30 min); ``--trees single_bf,backward_3x --controllers pd
--seeds 0-2 --conditions idle`` for others.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, replace
from pathlib import Path

from acromonk_bt.commands.common import print_table
from acromonk_bt.hw.config import load_hw_config

ROOT = Path(__file__).resolve().parents[1]
ROBOT_MARGIN_S = 0.002  # configs/robot.yaml's deadline margin
BURNER = "while True:\n    pass\n"
# The machine's own stalls: a process pinned to CPU argv[1] that only sleeps to 300 Hz ticks
# under SCHED_FIFO at argv[2] (where permitted, else normal scheduling) and prints each
# wake-up more than 2 ms late, as (CLOCK_MONOTONIC end, how late), when stopped.
SLEEPER = """
import json, os, signal, sys, time
try:
    os.sched_setaffinity(0, {int(sys.argv[1])})
    os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(int(sys.argv[2])))
except (AttributeError, PermissionError, OSError):
    pass
late = []
signal.signal(signal.SIGTERM, lambda *_: (print(json.dumps(late)), sys.exit(0)))
period, tick = 1.0 / 300.0, time.monotonic()
while True:
    tick += period
    time.sleep(max(0.0, tick - time.monotonic()))
    now = time.monotonic()
    if now - tick > 0.002:
        late.append((now, now - tick))
    if now - tick > period:
        tick = now  # one stall, one record (not the catch-up ticks after it)
"""


@dataclass(frozen=True)
class Flight:
    tree: str
    controller: str
    condition: str
    seed: int
    exit_code: int
    bars_advanced: int
    ticks: int
    max_torque_nm: float
    late_ticks: int
    max_late_s: float
    max_cycle_s: float
    load_1min: float
    stop: str
    window_s: tuple[float, float] = (math.nan, math.nan)  # CLOCK_MONOTONIC start, end
    machine_stopped_s: float = 0.0


def parse_seeds(text: str) -> list[int]:
    """``0-9``, ``3`` or ``0,4,7``."""
    seeds: list[int] = []
    for part in text.split(","):
        low, _, high = part.partition("-")
        seeds += range(int(low), int(high or low) + 1)
    return seeds


def _column(rows: list[dict[str, str]], key: str) -> list[float]:
    return [float(r[key]) for r in rows if r.get(key) and int(r["tick"]) > 0]


def fly(
    tree: str,
    controller: str,
    condition: str,
    seed: int,
    config: Path,
    folder: Path,
    record: bool,
) -> Flight:
    """One mission through the CLI; its outcome and the tick log's torques and lateness."""
    stem = f"{tree}_{controller}_{condition}_{seed}"
    log_path, json_path = folder / f"hw_{stem}.csv", folder / f"run_{stem}.json"
    command = [
        sys.executable,
        "-m",
        "acromonk_bt.cli",
        "run",
        "--backend",
        "hw",
        "--hw-config",
        str(config),
        "--tree",
        str(ROOT / "trees" / f"{tree}.yaml"),
        "--seed",
        str(seed),
        "--hw-log",
        str(log_path),
        "--json",
        str(json_path),
        "--runs-dir",
        str(folder / "runs"),
    ]
    if not record:
        command.append("--no-record")
    if controller != "mission":
        command += ["--controller", controller]
    started_s = time.monotonic()
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    window_s = (started_s, time.monotonic())
    load_1min = os.getloadavg()[0]
    report = json.loads(json_path.read_text()) if json_path.exists() else {}
    rows: list[dict[str, str]] = []
    if log_path.exists():
        with log_path.open(newline="") as f:
            rows = list(csv.DictReader(f))
    late = _column(rows, "late_s")
    torques = _column(rows, "torque_request_nm") + _column(rows, "torque_sent_nm")
    events = [r["event"] for r in rows if r["event"] not in ("", "reset", "closed")]
    stderr = done.stderr.strip().splitlines()
    stop = events[-1] if events else (stderr[-1] if done.returncode not in (0, 1) else "")
    return Flight(
        tree=tree,
        controller=controller,
        condition=condition,
        seed=seed,
        exit_code=done.returncode,
        bars_advanced=int(report.get("bars_advanced", 0)),
        ticks=len(late),
        max_torque_nm=max(map(abs, torques), default=math.nan),
        late_ticks=sum(v > ROBOT_MARGIN_S for v in late),
        max_late_s=max(late, default=math.nan),
        max_cycle_s=max(_column(rows, "cycle_s"), default=math.nan),
        load_1min=load_1min,
        stop=stop,
        window_s=window_s,
    )


@dataclass(frozen=True)
class Stalls:
    """What the sleepers saw during one condition: stalls later than 2 ms on any CPU, the
    latest, and the stalls of every CPU at once (start, end), CLOCK_MONOTONIC."""

    condition: str
    late_wakeups: int
    max_late_s: float
    duration_s: float
    machine: tuple[tuple[float, float], ...]

    def machine_stopped_s(self, start_s: float, end_s: float) -> float:
        """The longest time the whole machine stood still between two CLOCK_MONOTONIC times."""
        inside = [min(b, end_s) - max(a, start_s) for a, b in self.machine]
        return max((d for d in inside if d > 0.0), default=0.0)


def start_sleepers(priority: int) -> list[subprocess.Popen]:
    """One sleeper per CPU, pinned to it."""
    return [
        subprocess.Popen(
            [sys.executable, "-c", SLEEPER, str(cpu), str(priority)],
            stdout=subprocess.PIPE,
            text=True,
        )
        for cpu in sorted(os.sched_getaffinity(0))
    ]


def common_stalls(per_cpu: list[list[tuple[float, float]]]) -> list[tuple[float, float]]:
    """The spans (start, end) inside a stall of every CPU: the whole machine stopped."""
    common = per_cpu[0] if per_cpu else []
    for spans in per_cpu[1:]:
        common = [
            (max(a0, b0), min(a1, b1))
            for a0, a1 in common
            for b0, b1 in spans
            if max(a0, b0) < min(a1, b1)
        ]
    return common


def stop_sleepers(sleepers: list[subprocess.Popen], condition: str, started_s: float) -> Stalls:
    per_cpu = []
    for sleeper in sleepers:
        sleeper.terminate()
        out, _ = sleeper.communicate(timeout=10)
        per_cpu.append([(end - late, end) for end, late in json.loads(out or "[]")])
    late = [b - a for spans in per_cpu for a, b in spans]
    return Stalls(
        condition,
        len(late),
        max(late, default=0.0),
        time.monotonic() - started_s,
        tuple(common_stalls(per_cpu)),
    )


def burning(count: int) -> list[subprocess.Popen]:
    return [subprocess.Popen([sys.executable, "-c", BURNER]) for _ in range(count)]


def stop_burners(burners: list[subprocess.Popen]) -> None:
    for burner in burners:
        burner.kill()
    for burner in burners:
        burner.wait()


def _ms(value_s: float) -> str:
    return f"{value_s * 1e3:.2f}"


def print_flights(flights: list[Flight]) -> None:
    print_table(
        [
            "tree",
            "controller",
            "condition",
            "seed",
            "success",
            "bars",
            "max |tau| N m",
            f"ticks late > {ROBOT_MARGIN_S * 1e3:.0f} ms",
            "max late ms",
            "max cycle ms",
            "load 1 min",
            "machine stopped ms",
            "stop",
        ],
        [
            [
                f.tree,
                f.controller,
                f.condition,
                str(f.seed),
                "yes" if f.exit_code == 0 else "no",
                str(f.bars_advanced),
                f"{f.max_torque_nm:.2f}",
                f"{f.late_ticks}/{f.ticks}",
                _ms(f.max_late_s),
                _ms(f.max_cycle_s),
                f"{f.load_1min:.2f}",
                _ms(f.machine_stopped_s),
                f.stop,
            ]
            for f in flights
        ],
    )


def _finite_max(values) -> float:
    """The largest finite value (a flight stopped before its first tick has none)."""
    return max((v for v in values if math.isfinite(v)), default=math.nan)


def print_summary(flights: list[Flight]) -> None:
    groups: dict[tuple[str, str, str], list[Flight]] = {}
    for f in flights:
        groups.setdefault((f.tree, f.controller, f.condition), []).append(f)
    rows = []
    for (tree, controller, condition), group in groups.items():
        loads = [f.load_1min for f in group]
        rows.append(
            [
                tree,
                controller,
                condition,
                f"{sum(f.exit_code == 0 for f in group)}/{len(group)}",
                f"{_finite_max(f.max_torque_nm for f in group):.2f}",
                _ms(_finite_max(f.max_late_s for f in group)),
                _ms(_finite_max(f.max_cycle_s for f in group)),
                _ms(max(f.machine_stopped_s for f in group)),
                f"{min(loads):.2f}-{max(loads):.2f}",
            ]
        )
    print_table(
        [
            "tree",
            "controller",
            "condition",
            "completed",
            "max |tau| N m",
            "max late ms",
            "max cycle ms",
            "machine stopped ms",
            "load 1 min",
        ],
        rows,
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trees", default="forward_5x", help="shipped missions (forward_5x)")
    parser.add_argument(
        "--controllers", default="pd,tvlqr", help="pd, tvlqr or 'mission' (pd,tvlqr)"
    )
    parser.add_argument("--seeds", type=parse_seeds, default=parse_seeds("0-9"), help="0-9")
    parser.add_argument("--burners", type=int, default=2, help="CPU-bound processes (2)")
    parser.add_argument(
        "--conditions", default="idle,loaded", help="idle, loaded or both (idle,loaded)"
    )
    parser.add_argument("--config", type=Path, default=ROOT / "configs" / "virtual.yaml")
    parser.add_argument("--no-record", action="store_true", help="fly without recordings")
    parser.add_argument("--keep", type=Path, help="keep the tick logs and reports here")
    args = parser.parse_args()
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # the burners stop in `finally`
    trees = [t.strip() for t in args.trees.split(",")]
    controllers = [c.strip() for c in args.controllers.split(",")]
    conditions = [c.strip() for c in args.conditions.split(",")]
    flights: list[Flight] = []
    stalls: list[Stalls] = []
    # above the loop's priority: the loop cannot delay the sleepers
    priority = load_hw_config(args.config).control.realtime_priority + 1
    with tempfile.TemporaryDirectory() as tmp:
        folder = args.keep if args.keep is not None else Path(tmp)
        folder.mkdir(parents=True, exist_ok=True)
        for condition in conditions:
            burners = burning(args.burners) if condition == "loaded" else []
            sleepers, started_s = start_sleepers(priority), time.monotonic()
            condition_flights: list[Flight] = []
            try:
                for tree in trees:
                    for controller in controllers:
                        for seed in args.seeds:
                            flight = fly(
                                tree,
                                controller,
                                condition,
                                seed,
                                args.config,
                                folder,
                                not args.no_record,
                            )
                            condition_flights.append(flight)
                            print(
                                f"{tree} {controller} {condition} seed {seed}: exit "
                                f"{flight.exit_code}, {flight.bars_advanced} bars, load "
                                f"{flight.load_1min:.2f} {flight.stop}",
                                flush=True,
                            )
            finally:
                stalls.append(stop_sleepers(sleepers, condition, started_s))
                stop_burners(burners)
            flights += [
                replace(f, machine_stopped_s=stalls[-1].machine_stopped_s(*f.window_s))
                for f in condition_flights
            ]
    print()
    print(
        f"Shipped missions over the virtual moteus ({args.config.name}), recording "
        f"{'off' if args.no_record else 'on'}; loaded = {args.burners} CPU-bound processes "
        f"beside it; load 1 min = the machine's load average as each flight ended"
    )
    print_flights(flights)
    print()
    print_summary(flights)
    print()
    print("The machine's own stalls: a SCHED_FIFO process per CPU that only sleeps to 300 Hz")
    print("ticks, beside the flights (what they see is the machine's, not the loop's); every")
    print("CPU at once: the whole machine stopped")
    print_table(
        ["condition", "minutes", "stalls > 2 ms", "latest ms", "all CPUs at once", "longest ms"],
        [
            [
                s.condition,
                f"{s.duration_s / 60:.1f}",
                str(s.late_wakeups),
                _ms(s.max_late_s),
                str(len(s.machine)),
                _ms(max((b - a for a, b in s.machine), default=0.0)),
            ]
            for s in stalls
        ],
    )


if __name__ == "__main__":
    main()
