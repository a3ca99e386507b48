"""Where a virtual-robot tick's time goes, and whether a late one was the loop's or the machine's.

One mission flies on ``configs/virtual.yaml`` in this process, as ``acromonk run --backend hw``
builds it (the EKF, the MuJoCo plant in its own process, real time). Per tick: the estimator,
the tree (the rest of ``Runner.tick``: nodes, controller, clamp), the gap from the runner's
work to the backend's step, and from the backend's CAN log the CAN cycle and how late the
tick started; the first tick of each node (where lazily built work would show); the garbage
collections between the reset and the end, by generation. Beside the flight one sleeper per
CPU, pinned, under SCHED_FIFO above the loop (bench_virtual_load.py's) records the machine's
own stalls; every tick slower than ``--over-ms`` is listed with the stall that every CPU saw
at the same time, if one did (the whole machine stopped: the loop could not run).

Run: .venv/bin/python benchmarks/bench_virtual_ticks.py [--tree backward_3x] [--controller
tvlqr] [--seed 4] [--over-ms 3]  (real time: about the mission's duration plus ~10 s).
"""

from __future__ import annotations

import argparse
import collections
import gc
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # this checkout's package
sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_virtual_load import start_sleepers, stop_sleepers  # noqa: E402

from acromonk_bt.behaviors.loader import load_mission  # noqa: E402
from acromonk_bt.commands.common import print_table  # noqa: E402
from acromonk_bt.estimation.ekf import ImuEncoderEkf  # noqa: E402
from acromonk_bt.hw import load_hw_config, open_backend  # noqa: E402
from acromonk_bt.model import RobotModel  # noqa: E402
from acromonk_bt.runner import Runner  # noqa: E402


class TimedRunner(Runner):
    """``Runner.tick`` (and the estimator in it) and the backend's ``step`` timed, the tree's
    tip after each tick. The times go into arrays made here: the timing allocates nothing
    the garbage collector tracks, so it counts the mission's own collections."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        # per tick: tick start, estimator end, tick end, step entry, step exit, tip index
        self.times = np.full((self.max_ticks, 6), np.nan)
        self.tips: dict[str, int] = {}
        self.n = 0
        step, update = self.backend.step, self.estimator.update

        def timed_step() -> None:
            self.times[self.n, 3] = time.perf_counter()
            try:
                step()
            finally:
                self.times[self.n, 4] = time.perf_counter()
                self.n += 1

        def timed_update(*args, **kwargs):
            x = update(*args, **kwargs)
            self.times[self.n, 1] = time.perf_counter()
            return x

        self.backend.step = timed_step  # the instances', for this run
        self.estimator.update = timed_update

    def tick(self, frame, u_prev_nm):
        row = self.times[self.n]
        row[0] = time.perf_counter()
        result = super().tick(frame, u_prev_nm)
        row[2] = time.perf_counter()
        tip = self.tree.tip()
        row[5] = self.tips.setdefault(tip.name if tip is not None else "-", len(self.tips))
        return result


def _row(name: str, values_ms: np.ndarray) -> list[str]:
    if values_ms.size == 0:
        return [name, "0", "", "", "", ""]
    p50, p99, p999 = np.percentile(values_ms, [50, 99, 99.9])
    return [name, str(values_ms.size), f"{p50:.3f}", f"{p99:.3f}", f"{p999:.3f}",
            f"{values_ms.max():.3f}"]  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tree", default="backward_3x")
    parser.add_argument("--controller", default="tvlqr")
    parser.add_argument("--seed", type=int, default=4)
    parser.add_argument("--config", type=Path, default=ROOT / "configs" / "virtual.yaml")
    parser.add_argument("--over-ms", type=float, default=3.0, help="list ticks slower (3)")
    args = parser.parse_args()
    os.environ.setdefault("MUJOCO_GL", "disable")
    config = load_hw_config(args.config)
    mission = load_mission(ROOT / "trees" / f"{args.tree}.yaml", {"controller": args.controller})
    model = RobotModel()
    collected: list[tuple[float, int]] = []  # when, generation

    def on_gc(phase: str, info: dict) -> None:
        if phase == "start":
            collected.append((time.perf_counter(), info["generation"]))

    with tempfile.TemporaryDirectory() as tmp:
        log_path = Path(tmp) / "hw.csv"
        backend = open_backend(config, model=model, ladder=mission.ladder, log_path=log_path)
        runner = TimedRunner(mission, backend, ImuEncoderEkf(RobotModel(damping=True)), model)
        runner.setup()
        sleepers = start_sleepers(config.control.realtime_priority + 1)
        started_s = time.monotonic()
        gc.callbacks.append(on_gc)
        try:
            result = runner.run(seed=args.seed)
        finally:
            gc.callbacks.remove(on_gc)
            stalls = stop_sleepers(sleepers, "flight", started_s)
        rows = np.genfromtxt(log_path, delimiter=",", names=True, dtype=None, encoding="utf-8")
    print(f"{mission.name} {args.controller} seed {args.seed} on {args.config.name}: "
          f"{result.message}, load {os.getloadavg()[0]:.2f}")  # fmt: skip
    times = runner.times[: runner.n + 1]
    if np.isnan(times[-1, 2]):
        times = times[:-1]  # the last tick's step never came (the mission ended)
    n = len(times)
    est_ms = (times[:, 1] - times[:, 0]) * 1e3
    tree_ms = (times[:, 2] - times[:, 1]) * 1e3
    gap_ms = (times[:, 3] - times[:, 2]) * 1e3  # the clamp, apply, the tick log
    cycle_ms = np.asarray(rows["cycle_s"][1:], dtype=float) * 1e3
    late_ms = np.asarray(rows["late_s"][1:], dtype=float) * 1e3
    print_table(
        ["per tick", "ticks", "p50 ms", "p99 ms", "p99.9 ms", "max ms"],
        [
            _row("estimator", est_ms),
            _row("tree (nodes, controller)", tree_ms),
            _row("to the backend's step", gap_ms[np.isfinite(gap_ms)]),
            _row("CAN cycle", cycle_ms[np.isfinite(cycle_ms)]),
            _row("tick started late", late_ms[np.isfinite(late_ms)]),
        ],
    )
    names = {index: name for name, index in runner.tips.items()}
    tips = [names[int(i)] for i in times[:, 5]]
    first: dict[str, list[float]] = collections.defaultdict(list)
    for i in range(1, n):
        if tips[i] != tips[i - 1]:
            first[tips[i]].append(est_ms[i] + tree_ms[i])
    print()
    print_table(
        ["first tick of", "times", "max ms"],
        [[k, str(len(v)), f"{max(v):.3f}"] for k, v in sorted(first.items())],
    )
    flying = collections.Counter(
        gen for when, gen in collected if times[0, 0] <= when <= np.nanmax(times[:, 4])
    )  # from the first tick to the last step: the run's own collections are outside
    print(f"\ngarbage collections while the mission flew, by generation: {dict(flying)}")
    slow = []
    for i in range(n):
        work_ms = est_ms[i] + tree_ms[i]
        cycle = cycle_ms[i] if i < cycle_ms.size else float("nan")
        if max(work_ms, cycle) > args.over_ms:
            start, end = times[i, 0], times[i, 4]  # the tick's work, its wait and its cycle
            held = stalls.machine_stopped_s(start, end)
            slow.append([str(i), tips[i], f"{work_ms:.2f}", f"{cycle:.2f}", f"{held * 1e3:.1f}"])
    print(f"\nticks over {args.over_ms:g} ms (work or CAN cycle) and the machine stopped meanwhile")
    print_table(["tick", "node", "work ms", "cycle ms", "every CPU stalled ms"], slow)
    print(
        f"\nthe sleepers: {stalls.late_wakeups} stalls > 2 ms, the latest "
        f"{stalls.max_late_s * 1e3:.1f} ms; every CPU at once: {len(stalls.machine)}"
    )


if __name__ == "__main__":  # the plant's fork server imports this module
    main()
