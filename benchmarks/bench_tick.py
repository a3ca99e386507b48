"""The runner's tick without physics (estimator + tree + controller + safety clamp), with the
forward_5x tree; prints median / p99 / max per phase and controller, then the whole loop
iteration without physics with and without the rerun recorder.

The states come from the MuJoCo scene running the mission, but only ``Runner.tick`` is
timed: the backend's step and read are outside the measurement. The loop iteration is the
time from one tick's start to the next minus the backend's step and read: tick, apply,
TickLog.append and the recorder's ``on_tick`` (simulation truth), plus whatever the
recorder's worker thread takes from the loop (the GIL).

Run: .venv/bin/python benchmarks/bench_tick.py [--max-time S]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np
import rerun as rr

from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.commands.common import print_table
from acromonk_bt.estimation import ImuPassThrough
from acromonk_bt.model import RobotModel
from acromonk_bt.resources import resource_path
from acromonk_bt.runner import Runner
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig
from acromonk_bt.viz.recorder import Recorder
from acromonk_bt.viz.truth import SimTruth

TARGET_MEDIAN_US = 200.0  # issue 6; the paper's loop ran at 300 Hz (3.3 ms) on a Pi 4
RECORDING_MAX_RATIO = 2.0  # issue 7: median loop with recording <= 2x without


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


def time_loop(controller: str, max_time_s: float, rrd: Path | None) -> tuple[np.ndarray, float]:
    """Microseconds per loop iteration without physics (recording to ``rrd`` when given),
    and the seconds ``Runner.run`` took after the last tick (the recorder's final send)."""
    model = RobotModel()
    mission = load_mission(resource_path("trees", "forward_5x.yaml"), {"controller": controller})
    backend = SimBackend(SimConfig(scene=SceneConfig(ladder=mission.ladder)))
    recorder = None
    if rrd is not None:
        stream = rr.RecordingStream("acromonk_bt_bench")
        stream.save(rrd)
        recorder = Recorder(stream, truth=SimTruth(backend))
    runner = Runner(
        mission, backend, ImuPassThrough(model), model, max_time_s=max_time_s, recorder=recorder
    )
    starts = np.empty(runner.max_ticks + 1)
    physics = np.zeros(runner.max_ticks + 1)
    count = [0]
    tick, step, read = runner.tick, backend.step, backend.read

    def timed_tick(frame, u_prev_nm):
        starts[count[0]] = time.perf_counter()
        count[0] += 1
        return tick(frame, u_prev_nm)

    def timed(call):
        def wrapper():
            start = time.perf_counter()
            out = call()
            physics[count[0]] += time.perf_counter() - start
            return out

        return wrapper

    runner.tick, backend.step, backend.read = timed_tick, timed(step), timed(read)
    runner.run(seed=0)
    end = time.perf_counter()
    n = count[0]
    loop_s = np.diff(starts[:n]) - physics[1:n]
    if rrd is not None:
        stream.disconnect()
    return loop_s * 1e6, end - starts[n - 1]


def recording_table(max_time_s: float) -> bool:
    """Loop iteration with and without the recorder; True when within the ratio."""
    rows, ok = [], True
    with tempfile.TemporaryDirectory() as tmp:
        for controller in ("pd", "tvlqr"):
            medians = {}
            for recording in (False, True):
                rrd = Path(tmp) / f"{controller}.rrd" if recording else None
                us, tail_s = time_loop(controller, max_time_s, rrd)
                medians[recording] = float(np.median(us))
                size = f"{rrd.stat().st_size / 1e6:.1f}" if rrd is not None else "-"
                rows.append(
                    [
                        controller,
                        "yes" if recording else "no",
                        str(us.size),
                        f"{medians[recording]:.1f}",
                        f"{np.percentile(us, 99):.1f}",
                        f"{us.max():.1f}",
                        f"{tail_s * 1e3:.0f}",
                        size,
                    ]
                )
            ok &= medians[True] <= RECORDING_MAX_RATIO * medians[False]
    print()
    print("loop iteration without physics (tick + apply + log + recorder), forward_5x, sim truth")
    print_table(
        [
            "controller",
            "recording",
            "ticks",
            "median us",
            "p99 us",
            "max us",
            "after last tick ms",
            "rrd MB",
        ],
        rows,
    )
    verdict = "OK" if ok else "ABOVE TARGET"
    print(f"target: median with recording <= {RECORDING_MAX_RATIO:g}x without -> {verdict}")
    return ok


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
    recording_ok = recording_table(args.max_time)
    return 0 if worst_median <= TARGET_MEDIAN_US and recording_ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
