"""Simulation speed: SimBackend against raw ``mj_step`` on the same scene and sensors, side
by side, and the wall time of ``acromonk run --no-record`` (forward_5x), before and after
issue 17 in one run, interleaved.

Raw is ``mj_step`` on a second MjData of the backend's own model (same scene, same MuJoCo
sensors, same physics step, the torque set once per control period); SimBackend adds the
hook-on-bar damping, the seat detection and the sensor noise of what ``acromonk run`` uses.
Both run in alternating one-second blocks, so that the machine's load falls on both alike;
the ratio is what the target is about. "before" is the code of a baseline commit exported
with ``git archive`` (as in bench_startup.py) and run by this script in a subprocess.

Run: .venv/bin/python benchmarks/bench_sim.py [--baseline REV] [--seconds S] [--runs N]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_startup import (  # noqa: E402 (the benchmarks folder, not a package)
    BASELINE,
    _children_cpu_s,
    child_env,
    export,
)

TARGET_RATIO = 0.8  # issue 17: SimBackend >= 0.8 x raw mj_step
TARGET_RUN_WALL_S = 3.0  # issue 17: forward_5x in <= 3 s (31 s of mission)
FULL_MISSION_S = 30.9  # forward_5x's 31 s when the issue was filed
TARGET_REAL_TIME = 10.0  # issue 17: >= 10x real time if the mission is shortened
BLOCK_TICKS = 300  # one simulated second at 300 Hz

# ``acromonk run`` in a child that also reports when its mission loop started (the first
# tick) and ended (Runner.run returned), so the loop's own real-time factor is separate
# from start-up and from writing the figures
_TIMED_RUN = """
import resource, sys, time
start = time.perf_counter()
from acromonk_bt import runner
from acromonk_bt.viz import outputs
marks = {}
tick, run, finish = runner.Runner.tick, runner.Runner.run, outputs.RunOutputs.finish
def timed_tick(self, frame, u_prev_nm):
    marks.setdefault("first", time.perf_counter())
    return tick(self, frame, u_prev_nm)
def timed_run(self, seed=None):
    result = run(self, seed)
    marks["loop_end"] = time.perf_counter()
    return result
def timed_finish(self, result, title):
    begin = time.perf_counter()
    finish(self, result, title)
    marks["figure"] = time.perf_counter() - begin
runner.Runner.tick, runner.Runner.run = timed_tick, timed_run
outputs.RunOutputs.finish = timed_finish
from acromonk_bt.cli import main
code = main(sys.argv[1:])
own = resource.getrusage(resource.RUSAGE_SELF)
print(f"LOOP {marks['first'] - start:.4f} {marks['loop_end'] - marks['first']:.4f} "
      f"{marks['figure']:.4f} {own.ru_utime + own.ru_stime:.4f}")
sys.exit(code)
"""


def _swing_torque(t: float, elbow_rad: float, elbow_rad_s: float) -> float:
    """PD on a 1 rad elbow swing: the robot pumps while hanging, hook seated throughout."""
    reference = 0.9 * math.sin(2.5 * t) + 0.4 * math.sin(6.0 * t)
    return 4.0 * (reference - elbow_rad) - 0.2 * elbow_rad_s


def side_by_side(case: str, seconds: float) -> dict[str, float]:
    """Physics steps per second of raw mj_step and of SimBackend, alternating blocks."""
    import mujoco

    from acromonk_bt.backend import FixedPoint, InitialCondition
    from acromonk_bt.sim.backend import SimBackend

    backend = SimBackend()  # the default config: what acromonk run uses (noisy sensors)
    if case == "swinging":
        start = InitialCondition(fixed_point=None, support_bar=2, x=(0.3, 0.0, 0.0, 0.0))
    else:
        start = InitialCondition(fixed_point=FixedPoint.B, support_bar=2)
    backend.reset(start)
    scene, m = backend.scene, backend.model
    raw = scene.new_data()
    mujoco.mj_copyData(raw, m, backend.data)
    elbow_q, elbow_v = scene.qpos_adr["elbow"], scene.dof_adr["elbow"]
    actuator, substeps, swing = scene.actuator, backend.substeps, case == "swinging"
    wall = {"raw": 0.0, "backend": 0.0}
    cpu = {"raw": 0.0, "backend": 0.0}
    blocks = max(1, round(seconds))
    for _ in range(blocks):
        c0 = time.process_time()
        t0 = time.perf_counter()
        for _ in range(BLOCK_TICKS):
            if swing:
                raw.ctrl[actuator] = _swing_torque(raw.time, raw.qpos[elbow_q], raw.qvel[elbow_v])
            mujoco.mj_step(m, raw, substeps)
        t1, c1 = time.perf_counter(), time.process_time()
        for _ in range(BLOCK_TICKS):
            if swing:
                frame = backend.read()
                backend.apply(
                    _swing_torque(frame.time_s, frame.elbow_pos_rad, frame.elbow_vel_rad_s)
                )
            backend.step()
        t2, c2 = time.perf_counter(), time.process_time()
        wall["raw"] += t1 - t0
        wall["backend"] += t2 - t1
        cpu["raw"] += c1 - c0
        cpu["backend"] += c2 - c1
    steps = blocks * BLOCK_TICKS * substeps
    return {
        "raw": steps / wall["raw"],
        "backend": steps / wall["backend"],
        "cpu_ratio": cpu["raw"] / cpu["backend"],
        "physics_hz": 1.0 / m.opt.timestep,
        "seconds": blocks * BLOCK_TICKS / 300.0,
    }


def worker(seconds: float) -> None:
    """Print the side-by-side figures of the acromonk_bt on sys.path as JSON."""
    print(json.dumps({case: side_by_side(case, seconds) for case in ("swinging", "B")}))


def run_worker(tree: Path, seconds: float) -> dict:
    env = {**os.environ, "PYTHONPATH": str(tree), "MUJOCO_GL": "disable"}
    out = subprocess.run(
        [sys.executable, __file__, "--worker", "--seconds", str(seconds)],
        cwd=tree,
        env=env,
        check=True,
        capture_output=True,
        text=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def run_mission(tree: Path, cache: Path, runs: Path) -> dict[str, float]:
    """``acromonk run --no-record --seed 7`` in ``tree``: wall s of the whole command, its
    CPU s (with the figure's process, if any) and the command's own, the simulated s, and
    the wall s to the first tick, of the mission loop and of writing joints.png after it.

    ``cache`` is the run's XDG_CACHE_HOME (TVLQR gains) and, under it, matplotlib's (its
    font list: a fresh one costs matplotlib seconds at the first figure)."""
    env = child_env(cache)  # bytecode under the temporary folder, written by the warm-up
    env["MPLCONFIGDIR"] = str(cache / "matplotlib")
    command = ["run", "--no-record", "--seed", "7", "--runs-dir", str(runs)]
    cpu = _children_cpu_s()
    start = time.perf_counter()
    out = subprocess.run(
        [sys.executable, "-c", _TIMED_RUN, *command],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
    )
    wall_s = time.perf_counter() - start
    total = [line for line in out.stdout.splitlines() if line.split()[:1] == ["total"]]
    loop = [line for line in out.stdout.splitlines() if line.startswith("LOOP ")]
    if out.returncode != 0 or not total or not loop:
        raise RuntimeError(f"acromonk run failed in {tree}: {out.stderr.strip()[-500:]}")
    first_s, loop_s, figure_s, own_cpu_s = (float(v) for v in loop[-1].split()[1:])
    return {
        "wall": wall_s,
        "cpu": _children_cpu_s() - cpu,
        "own_cpu": own_cpu_s,
        "simulated": float(total[-1].split()[-1]),
        "first_tick": first_s,
        "loop": loop_s,
        "figure": figure_s,
    }


def trees(before: Path) -> dict[str, Path]:
    return {"before": before, "after": ROOT}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default=BASELINE, help=f"before (default {BASELINE})")
    parser.add_argument("--seconds", type=float, default=20.0, help="simulated s per case")
    parser.add_argument("--runs", type=int, default=2, help="acromonk run repeats (median)")
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        worker(args.seconds)
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        before = export(args.baseline, tmp_path / "before")
        runs = tmp_path / "runs"
        runs.mkdir()
        # a machine that has run a mission before: gains and matplotlib's font list cached
        # (a first run's start-up is bench_startup.py's cold figure)
        for code, tree in trees(before).items():
            run_mission(tree, tmp_path / f"cache-{code}", runs)
        sims = {code: run_worker(tree, args.seconds) for code, tree in trees(before).items()}
        missions: dict[str, list[dict[str, float]]] = {"before": [], "after": []}
        for _ in range(args.runs):
            for code, tree in trees(before).items():
                missions[code].append(run_mission(tree, tmp_path / f"cache-{code}", runs))
    print(
        f"SimBackend vs raw mj_step, same model and data layout, alternating 1 s blocks, "
        f"{args.seconds:g} s per case; load average {os.getloadavg()[0]:.2f} on "
        f"{os.cpu_count()} CPUs"
    )
    header = ("case", "code", "physics Hz", "raw steps/s", "SimBackend steps/s", "ratio")
    header += ("ratio of CPU times",)
    widths = (20, 7, 10, 12, 19, 6, 18)
    print("  ".join(h.ljust(w) for h, w in zip(header, widths, strict=True)))
    print("  ".join("-" * w for w in widths))
    worst = math.inf
    for case in ("swinging", "B"):
        for code in ("before", "after"):
            r = sims[code][case]
            ratio = r["backend"] / r["raw"]
            if code == "after":
                worst = min(worst, ratio)
            name = "hanging, swinging" if case == "swinging" else "double support (B)"
            cells = (name, code, f"{r['physics_hz']:.0f}", f"{r['raw']:.0f}")
            cells += (f"{r['backend']:.0f}", f"{ratio:.2f}", f"{r['cpu_ratio']:.2f}")
            print("  ".join(c.ljust(w) for c, w in zip(cells, widths, strict=True)))
    print(
        f"target: SimBackend >= {TARGET_RATIO:g} x raw -> "
        f"{'OK' if worst >= TARGET_RATIO else 'BELOW TARGET'} (worst {worst:.2f})"
    )
    print()
    print(
        f"acromonk run --no-record --seed 7 (forward_5x, PD, EKF), median of {args.runs}; "
        "the loop is first tick to the mission's end (no start-up, no figures); figure s: "
        "writing joints.png after the loop; CPU s: all processes, own: the command's alone"
    )
    header = ("code", "mission s", "wall s", "CPU s", "own CPU s", "x real time")
    header += ("first tick s", "loop s", "loop x real time", "figure s")
    widths = (6, 9, 6, 5, 9, 11, 12, 6, 16, 8)
    print("  ".join(h.ljust(w) for h, w in zip(header, widths, strict=True)))
    print("  ".join("-" * w for w in widths))
    med = {
        code: {k: statistics.median(r[k] for r in missions[code]) for k in missions[code][0]}
        for code in ("before", "after")
    }
    for code in ("before", "after"):
        r = med[code]
        cells = (code, f"{r['simulated']:.1f}", f"{r['wall']:.2f}", f"{r['cpu']:.2f}")
        cells += (f"{r['own_cpu']:.2f}", f"{r['simulated'] / r['wall']:.1f}")
        cells += (f"{r['first_tick']:.2f}", f"{r['loop']:.2f}")
        cells += (f"{r['simulated'] / r['loop']:.1f}", f"{r['figure']:.2f}")
        print("  ".join(c.ljust(w) for c, w in zip(cells, widths, strict=True)))
    after = med["after"]
    if after["simulated"] >= FULL_MISSION_S:
        ok_run = after["wall"] <= TARGET_RUN_WALL_S
    else:
        ok_run = after["simulated"] / after["wall"] >= TARGET_REAL_TIME
    print(
        f"target: the whole command in <= {TARGET_RUN_WALL_S:g} s for 31 s of mission "
        f"(>= {TARGET_REAL_TIME:g}x real time for a shorter one) -> "
        f"{'OK' if ok_run else 'ABOVE TARGET'} ({after['simulated'] / after['wall']:.1f}x; "
        f"the loop alone {after['simulated'] / after['loop']:.1f}x)"
    )
    return 0 if worst >= TARGET_RATIO and ok_run else 1


if __name__ == "__main__":
    raise SystemExit(main())
