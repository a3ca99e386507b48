"""The shipped missions over seeds, controllers and Python environments (e.g. one per MuJoCo
release): one ``acromonk run`` process at a time, a CSV row per run, then a table.

Run (each environment needs the project's dependencies; the package is this checkout)::

    python benchmarks/mission_matrix.py run --out matrix.csv \\
        --python .venv/bin/python --python /work/venvs/mj410/bin/python
    python benchmarks/mission_matrix.py table matrix.csv

Every run is ``python -m acromonk_bt.cli run --tree trees/X.yaml --controller C --seed S
--no-record --json out.json`` (``--base-parameters``: with that flag, the identified robot of
docs/fidelity.md, flying the plans of this checkout's trajectories/) with this checkout first
on PYTHONPATH, so the package under test is this one whatever the environment has
installed. Rows are appended as runs finish, and a row already in the CSV (same mujoco
version, mission, controller, seed) is not run again, so an interrupted campaign resumes
where it stopped. Not a ``bench_*.py``: at about 25 s of CPU per run, the default 160 runs
per environment take over an hour.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
MISSIONS = ("forward_5x", "backward_3x", "recovery_demo", "irregular_ladder")
CONTROLLERS = ("pd", "tvlqr")
COLUMNS = (
    "mujoco",
    "mission",
    "controller",
    "seed",
    "exit_code",
    "success",
    "bars_advanced",
    "recoveries",
    "duration_s",
    "energy_j",
    "max_torque_nm",
    "seat_pushes",
    "seat_s",
    "seat_energy_j",
    "wall_s",
    "message",
)


def _mujoco_version(python: str) -> str:
    code = "import mujoco; print(mujoco.__version__)"
    return subprocess.run(
        [python, "-c", code], check=True, capture_output=True, text=True
    ).stdout.strip()


def _done(out: Path) -> set[tuple[str, str, str, str]]:
    if not out.exists():
        return set()
    with out.open(newline="", encoding="utf-8") as f:
        return {(r["mujoco"], r["mission"], r["controller"], r["seed"]) for r in csv.DictReader(f)}


def _one_run(
    python: str, mission: str, controller: str, seed: int, tmp: Path, extra: list[str]
) -> dict:
    """One ``acromonk run`` (with ``extra`` arguments) in a child process; its JSON report
    reduced to one row."""
    report = tmp / "report.json"
    report.unlink(missing_ok=True)
    cmd = [
        python,
        "-m",
        "acromonk_bt.cli",
        "run",
        "--tree",
        str(ROOT / "trees" / f"{mission}.yaml"),
    ]
    cmd += ["--controller", controller, "--seed", str(seed), "--no-record"]
    cmd += ["--json", str(report), "--runs-dir", str(tmp / "runs"), *extra]
    env = dict(
        os.environ, PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")])
    )
    began = time.perf_counter()
    proc = subprocess.run(cmd, cwd=tmp, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - began
    lines = (proc.stdout.splitlines() or [""])[:1] + proc.stderr.strip().splitlines()[-1:]
    row = {"exit_code": proc.returncode, "wall_s": f"{wall:.1f}", "message": " | ".join(lines)}
    if report.exists():
        data = json.loads(report.read_text(encoding="utf-8"))
        totals = data["totals"]
        row |= {
            "success": int(bool(data["success"])),
            "bars_advanced": data["bars_advanced"],
            "recoveries": data["recoveries"],
            "duration_s": f"{totals['duration_s']:.3f}",
            "energy_j": f"{totals['energy_j']:.3f}",
            "max_torque_nm": f"{totals['max_torque_nm']:.3f}",
            # the catches' seat phases (their pushes, time and elbow work), summed
            "seat_pushes": sum(c["pushes"] for c in data["catches"]),
            "seat_s": f"{sum(c['seat_s'] for c in data['catches']):.3f}",
            "seat_energy_j": f"{sum(c['seat_energy_j'] for c in data['catches']):.3f}",
        }
    else:
        row |= {"success": 0}
    return row


def run(args: argparse.Namespace) -> int:
    """Seed by seed, so that an interrupted campaign has every cell covered alike, and each
    run in every environment before the next, so that versions compare run for run."""
    pythons = [os.path.abspath(p) for p in args.python]  # keep the venv's link, not its target
    versions = {p: _mujoco_version(p) for p in pythons}
    done = _done(args.out)
    todo = [
        (p, m, c, s)
        for s in range(args.seeds)
        for m in args.missions.split(",")
        for c in args.controllers.split(",")
        for p in pythons
        if (versions[p], m, c, str(s)) not in done
    ]
    print(
        f"mujoco {', '.join(versions.values())}: {len(todo)} runs to go -> {args.out}", flush=True
    )
    extra = ["--base-parameters"] if args.base_parameters else []
    new_file = not args.out.exists()
    with (
        tempfile.TemporaryDirectory() as tmp,
        args.out.open("a", newline="", encoding="utf-8") as f,
    ):
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        if new_file:
            writer.writeheader()
        for k, (python, mission, controller, seed) in enumerate(todo, 1):
            row = _one_run(python, mission, controller, seed, Path(tmp), extra)
            row |= {"mujoco": versions[python], "mission": mission, "controller": controller}
            row["seed"] = seed
            writer.writerow(row)
            f.flush()
            print(
                f"[{k}/{len(todo)}] mujoco {versions[python]} {mission} {controller} seed {seed}: "
                f"exit {row['exit_code']}",
                flush=True,
            )
    return 0


def _mean(rows: list[dict], column: str) -> float:
    return sum(float(r[column]) for r in rows) / len(rows) if rows else float("nan")


def table(args: argparse.Namespace) -> int:
    """Markdown: successes, and mean duration and energy of the successful runs, per mission x
    controller x mujoco; then how many runs came out the same in every version."""
    cells: dict[tuple[str, str, str], list[dict]] = defaultdict(list)
    for path in args.csv:
        with path.open(newline="", encoding="utf-8") as f:
            for r in csv.DictReader(f):
                cells[(r["mission"], r["controller"], r["mujoco"])].append(r)
    print(
        "| mission | controller | mujoco | success | mean duration s | mean energy J | bars "
        "| seat pushes (runs with one) | mean seat s | mean seat energy J |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    order = {m: i for i, m in enumerate(MISSIONS)}
    for key in sorted(cells, key=lambda k: (order.get(k[0], 99), k[0], k[1], k[2])):
        rows = cells[key]
        wins = [r for r in rows if r["success"] == "1"]
        bars = sorted({r["bars_advanced"] for r in rows if r["bars_advanced"]})
        seat = [r for r in rows if r.get("seat_s")]  # rows from before the seat phase: none
        pushes = [int(r["seat_pushes"]) for r in seat]
        print(
            f"| {key[0]} | {key[1]} | {key[2]} | {len(wins)}/{len(rows)} | "
            f"{_mean(wins, 'duration_s'):.2f} | {_mean(wins, 'energy_j'):.2f} | {', '.join(bars)} "
            f"| {sum(pushes)} ({sum(n > 0 for n in pushes)}) | {_mean(seat, 'seat_s'):.3f} "
            f"| {_mean(seat, 'seat_energy_j'):.3f} |"
        )
    runs: dict[tuple[str, str, str], dict[str, tuple]] = defaultdict(dict)
    outcome = ("success", "bars_advanced", "recoveries", "duration_s", "energy_j", "max_torque_nm")
    for (mission, controller, version), rows in cells.items():
        for r in rows:
            runs[(mission, controller, r["seed"])][version] = tuple(r[c] for c in outcome)
    versions = sorted({k[2] for k in cells})
    paired = [v for v in runs.values() if len(v) == len(versions)]
    same = sum(len(set(v.values())) == 1 for v in paired)
    print(
        f"\nRuns in all of mujoco {', '.join(versions)}: {len(paired)}; identical in every "
        f"version (outcome, bars, recoveries, duration, energy, max torque): {same}"
    )
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", required=True)
    p_run = sub.add_parser("run", help="run the matrix in one environment, append to the CSV")
    p_run.add_argument(
        "--python",
        action="append",
        help="interpreter of an environment; repeat for several (default: this one)",
    )
    p_run.add_argument("--out", type=Path, required=True, help="CSV, appended to")
    p_run.add_argument("--missions", default=",".join(MISSIONS))
    p_run.add_argument("--controllers", default=",".join(CONTROLLERS))
    p_run.add_argument("--seeds", type=int, default=10, help="seeds 0..N-1 (default 10)")
    p_run.add_argument(
        "--base-parameters",
        action="store_true",
        help="fly the robot of models/identified.yaml's 'inertial' option (acromonk run "
        "--base-parameters); a CSV of its own: rows are keyed by version, not by this",
    )
    p_run.set_defaults(func=run)
    p_table = sub.add_parser("table", help="print the per-version table of one or more CSVs")
    p_table.add_argument("csv", type=Path, nargs="+")
    p_table.set_defaults(func=table)
    args = parser.parse_args()
    if args.command == "run" and not args.python:
        args.python = [sys.executable]
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
