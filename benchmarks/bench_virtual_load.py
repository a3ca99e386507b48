"""The virtual robot flies forward_5x in real time, idle and beside CPU-bound processes.

Each mission is ``acromonk run --backend hw --hw-config configs/virtual.yaml --seed S``, as a
user types it (a process of its own, recording on), once on the machine as it is and once
with ``--burners`` processes spinning on the CPU beside it (started here, stopped after).
The table gives, per seed and condition, whether the mission completed, its ticks, the
ticks whose command went out later than the robot's 2 ms deadline margin (configs/robot.yaml;
the virtual config stops at 20 ms) and the latest one, from the backend's tick log.

Run: ``.venv/bin/python benchmarks/bench_virtual_load.py [--seeds 0-9] [--controller tvlqr]``
(about 45 s per mission: 31 s of mission in real time plus start-up).
"""

from __future__ import annotations

import argparse
import csv
import json
import signal
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from acromonk_bt.commands.common import print_table

ROOT = Path(__file__).resolve().parents[1]
ROBOT_MARGIN_S = 0.002  # configs/robot.yaml's deadline margin
BURNER = "while True:\n    pass\n"


@dataclass(frozen=True)
class Flight:
    seed: int
    condition: str
    exit_code: int
    bars_advanced: int
    ticks: int
    late_ticks: int
    max_late_s: float
    stop: str


def parse_seeds(text: str) -> list[int]:
    """``0-9``, ``3`` or ``0,4,7``."""
    seeds: list[int] = []
    for part in text.split(","):
        low, _, high = part.partition("-")
        seeds += range(int(low), int(high or low) + 1)
    return seeds


def fly(
    seed: int, condition: str, config: Path, folder: Path, record: bool, controller: str | None
) -> Flight:
    """One mission through the CLI; its outcome and the tick log's lateness."""
    log_path = folder / f"hw_{condition}_{seed}.csv"
    json_path = folder / f"run_{condition}_{seed}.json"
    command = [
        sys.executable,
        "-m",
        "acromonk_bt.cli",
        "run",
        "--backend",
        "hw",
        "--hw-config",
        str(config),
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
    if controller is not None:
        command += ["--controller", controller]
    done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    report = json.loads(json_path.read_text()) if json_path.exists() else {}
    rows: list[dict[str, str]] = []
    if log_path.exists():
        with log_path.open(newline="") as f:
            rows = list(csv.DictReader(f))
    late = [float(r["late_s"]) for r in rows if r["late_s"] and int(r["tick"]) > 0]
    events = [r["event"] for r in rows if r["event"] not in ("", "reset", "closed")]
    stderr = done.stderr.strip().splitlines()
    stop = events[-1] if events else (stderr[-1] if done.returncode not in (0, 1) else "")
    return Flight(
        seed=seed,
        condition=condition,
        exit_code=done.returncode,
        bars_advanced=int(report.get("bars_advanced", 0)),
        ticks=len(late),
        late_ticks=sum(v > ROBOT_MARGIN_S for v in late),
        max_late_s=max(late, default=float("nan")),
        stop=stop,
    )


def burning(count: int) -> list[subprocess.Popen]:
    return [subprocess.Popen([sys.executable, "-c", BURNER]) for _ in range(count)]


def stop_burners(burners: list[subprocess.Popen]) -> None:
    for burner in burners:
        burner.kill()
    for burner in burners:
        burner.wait()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=parse_seeds, default=parse_seeds("0-1"), help="0-1")
    parser.add_argument("--burners", type=int, default=2, help="CPU-bound processes (2)")
    parser.add_argument(
        "--conditions", default="idle,loaded", help="idle, loaded or both (idle,loaded)"
    )
    parser.add_argument("--config", type=Path, default=ROOT / "configs" / "virtual.yaml")
    parser.add_argument("--no-record", action="store_true", help="fly without recordings")
    parser.add_argument("--controller", help="pd or tvlqr (default: the mission's, pd)")
    args = parser.parse_args()
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # the burners stop in `finally`
    conditions = [c.strip() for c in args.conditions.split(",")]
    flights: list[Flight] = []
    with tempfile.TemporaryDirectory() as tmp:
        for condition in conditions:
            burners = burning(args.burners) if condition == "loaded" else []
            try:
                for seed in args.seeds:
                    flight = fly(
                        seed, condition, args.config, Path(tmp), not args.no_record, args.controller
                    )
                    flights.append(flight)
                    print(
                        f"{condition} seed {seed}: exit {flight.exit_code}, "
                        f"{flight.bars_advanced} bars {flight.stop}",
                        flush=True,
                    )
            finally:
                stop_burners(burners)
    print()
    print(
        f"forward_5x ({args.controller or 'its controller'}) over the virtual moteus "
        f"({args.config.name}), loaded = {args.burners} CPU-bound processes beside it"
    )
    print_table(
        [
            "condition",
            "seed",
            "success",
            "bars",
            "ticks",
            f"late > {ROBOT_MARGIN_S * 1e3:.0f} ms",
            "max late (ms)",
            "stop",
        ],
        [
            [
                f.condition,
                str(f.seed),
                "yes" if f.exit_code == 0 else "no",
                str(f.bars_advanced),
                str(f.ticks),
                str(f.late_ticks),
                f"{f.max_late_s * 1e3:.2f}",
                f.stop,
            ]
            for f in flights
        ],
    )
    for condition in conditions:
        mine = [f for f in flights if f.condition == condition]
        print(f"{condition}: {sum(f.exit_code == 0 for f in mine)}/{len(mine)} completed")


if __name__ == "__main__":
    main()
