"""The runner's tick as ``acromonk run`` builds it (forward_5x tree, the EKF on the damped
model, the controller), timed per tick without physics: before and after issue 17, in one
run, interleaved; then the loop iteration with and without the rerun recorder.

"before" is the old path on today's tree: the filterpy EKF with Pinocchio's Jacobian
(``estimation.ekf_filterpy``) and controllers that re-prepare their plan (resample, convert,
hash, look the gains up) at every swing's start. "after" is the numpy EKF and plans
prepared once at setup. The runs alternate (before, after, before, after, ...) so that the
load other processes put on the machine falls on both alike.

Only ``Runner.tick`` is timed (estimator + tree + controller + clamp); the backend's step
and read are outside the measurement. The Pi 4 budget is the 300 Hz period, 3.3 ms; a Pi 4
runs Python numerics ~5x slower than this machine, so the budget here is ~660 us, and each
figure is shown beside its Pi 4 estimate (x5).

Run: .venv/bin/python benchmarks/bench_tick.py [--rounds N] [--max-time S] [--no-recording]
"""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # this checkout's package
from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.commands.common import print_table
from acromonk_bt.control.base import Controller
from acromonk_bt.estimation.ekf import ImuEncoderEkf
from acromonk_bt.estimation.ekf_filterpy import FilterpyEkf
from acromonk_bt.model import RobotModel
from acromonk_bt.resources import resource_path
from acromonk_bt.runner import Runner
from acromonk_bt.sim.backend import SimBackend, SimConfig
from acromonk_bt.sim.scene import SceneConfig

TARGET_MEDIAN_US = 150.0  # issue 17, whole tick with the EKF on this machine
TARGET_P99_US = 400.0
OVER_BUDGET_US = 1000.0  # issue 17: no tick over 1 ms for a reason of ours
PI4_PERIOD_US = 1e6 / 300.0  # the robot's 300 Hz loop
PI4_SLOWDOWN = 5.0  # a Pi 4 runs Python numerics ~5x slower than this machine
BUDGET_HERE_US = PI4_PERIOD_US / PI4_SLOWDOWN
RECORDING_MAX_RATIO = 2.0  # issue 7: median loop with recording <= 2x without


@contextlib.contextmanager
def per_swing_preparation() -> Iterator[None]:
    """The old controllers: every ``reset`` (each swing's start) prepares its plan again."""
    original = Controller.reset

    def reset(self: Controller, trajectory):
        self._prepared = False
        original(self, trajectory)

    Controller.reset = reset
    try:
        yield
    finally:
        Controller.reset = original


def make_runner(controller: str, before: bool, max_time_s: float, recorder=None) -> Runner:
    """What ``acromonk run --controller <controller>`` builds, with the old or new EKF."""
    mission = load_mission(resource_path("trees", "forward_5x.yaml"), {"controller": controller})
    backend = SimBackend(SimConfig(scene=SceneConfig(ladder=mission.ladder)))
    damped = RobotModel(damping=True)
    estimator = FilterpyEkf(damped) if before else ImuEncoderEkf(damped)
    if recorder is not None:
        recorder = recorder(backend)
    return Runner(
        mission, backend, estimator, RobotModel(), max_time_s=max_time_s, recorder=recorder
    )


def time_ticks(controller: str, before: bool, max_time_s: float) -> dict[str, np.ndarray]:
    """Microseconds per tick (wall, and this thread's CPU), and per tick: a swing running,
    a swing's first tick."""
    runner = make_runner(controller, before, max_time_s)
    runner.setup()  # plans and gains, before the clock runs (as Runner.run would)
    samples = np.empty(runner.max_ticks)
    cpu = np.empty(runner.max_ticks)
    count = [0]
    tick = runner.tick

    def timed(frame, u_prev_nm):
        start, start_cpu = time.perf_counter(), time.thread_time()
        out = tick(frame, u_prev_nm)
        samples[count[0]] = time.perf_counter() - start
        cpu[count[0]] = time.thread_time() - start_cpu
        count[0] += 1
        return out

    runner.tick = timed
    with per_swing_preparation() if before else contextlib.nullcontext():
        result = runner.run(seed=0)
    n = count[0]
    swing = result.log.swing[:n]
    starts = np.r_[swing[0] >= 0, (swing[1:] >= 0) & (swing[1:] != swing[:-1])]
    return {
        "us": samples[:n] * 1e6,
        "cpu_us": cpu[:n] * 1e6,
        "swinging": swing >= 0,
        "swing_start": starts,
    }


def tick_table(rounds: int, max_time_s: float) -> bool:
    """The interleaved before/after table; True when "after" meets the targets."""
    cases = [(c, before) for c in ("pd", "tvlqr") for before in (True, False)]
    runs: dict[tuple[str, bool], list[dict[str, np.ndarray]]] = {case: [] for case in cases}
    for _ in range(rounds):
        for case in cases:
            runs[case].append(time_ticks(*case, max_time_s))
    rows, ok = [], True
    for (controller, before), parts in runs.items():
        us = np.concatenate([p["us"] for p in parts])
        cpu = np.concatenate([p["cpu_us"] for p in parts])
        starts = np.concatenate([p["swing_start"] for p in parts])
        median, p99 = float(np.median(us)), float(np.percentile(us, 99))
        if not before:
            ok &= median <= TARGET_MEDIAN_US and p99 <= TARGET_P99_US
        rows.append(
            [
                controller,
                "before" if before else "after",
                str(us.size),
                f"{median:.0f}",
                f"{p99:.0f}",
                f"{us.max():.0f}",
                f"{us[starts].max():.0f}",
                str(int(np.sum(us > OVER_BUDGET_US))),
                f"{np.median(cpu):.0f} / {np.percentile(cpu, 99):.0f} / {cpu.max():.0f}",
                f"{median * PI4_SLOWDOWN / 1e3:.2f} / {p99 * PI4_SLOWDOWN / 1e3:.2f}",
            ]
        )
    print(
        "Runner.tick with the EKF (estimator + tree + controller + clamp), forward_5x, "
        f"no physics; {rounds} interleaved round(s) of {max_time_s:g} s per case"
    )
    print(
        f"Pi 4 budget: {PI4_PERIOD_US / 1e3:.1f} ms at 300 Hz; a Pi 4 is ~{PI4_SLOWDOWN:g}x "
        f"slower, so {BUDGET_HERE_US:.0f} us here. Load average "
        f"{os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs (wall p99 and max include the OS "
        "preempting this process; the CPU columns are this thread's own time)"
    )
    print_table(
        [
            "controller",
            "path",
            "ticks",
            "median us",
            "p99 us",
            "max us",
            "swing start max us",
            "ticks > 1 ms",
            "CPU median / p99 / max us",
            "Pi 4 est. median / p99 ms",
        ],
        rows,
    )
    verdict = "OK" if ok else "ABOVE TARGET"
    print(
        f"target (after): median <= {TARGET_MEDIAN_US:.0f} us, p99 <= {TARGET_P99_US:.0f} us "
        f"-> {verdict}"
    )
    return ok


def time_loop(controller: str, max_time_s: float, rrd: Path | None) -> tuple[np.ndarray, float]:
    """Microseconds per loop iteration without physics (recording to ``rrd`` when given),
    and the seconds ``Runner.run`` took after the last tick (the recorder's final send)."""
    import rerun as rr

    from acromonk_bt.viz.recorder import Recorder
    from acromonk_bt.viz.truth import SimTruth

    stream = None
    recorder = None
    if rrd is not None:
        stream = rr.RecordingStream("acromonk_bt_bench")
        stream.save(rrd)

        def recorder(backend):
            return Recorder(stream, truth=SimTruth(backend))

    runner = make_runner(controller, False, max_time_s, recorder)
    backend = runner.backend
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
    if stream is not None:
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
                        f"{medians[recording]:.0f}",
                        f"{np.percentile(us, 99):.0f}",
                        f"{us.max():.0f}",
                        f"{tail_s * 1e3:.0f}",
                        size,
                    ]
                )
            ok &= medians[True] <= RECORDING_MAX_RATIO * medians[False]
    print()
    print("loop iteration without physics (tick + apply + log + recorder), forward_5x, EKF")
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
    parser.add_argument("--rounds", type=int, default=2, help="interleaved rounds per case")
    parser.add_argument("--max-time", type=float, default=40.0, help="mission seconds per run")
    parser.add_argument("--no-recording", action="store_true", help="skip the recorder table")
    args = parser.parse_args()
    ok = tick_table(args.rounds, args.max_time)
    if not args.no_recording:
        ok &= recording_table(args.max_time)
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
