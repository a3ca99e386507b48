"""Which threads of a hardware run go real-time, and what keeps the loop's deadline.

Under SCHED_FIFO a thread is not preempted by another of its priority: only the threads a
CAN cycle needs (and the Python threads, which share its GIL) may run at the loop's; the
virtual plant runs one below it; a recording's native encoders stay at normal priority.
"""

from __future__ import annotations

import os
import threading
import uuid

import pytest
import rerun as rr
from runner_support import PinnedBackend

from acromonk_bt.backend import FixedPoint, InitialCondition
from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.estimation import ImuPassThrough
from acromonk_bt.hw import open_virtual, plant_priority
from acromonk_bt.hw.config import parse_hw_config
from acromonk_bt.hw.scheduling import process_thread_ids
from acromonk_bt.model import RobotModel
from acromonk_bt.runner import Runner
from acromonk_bt.viz.outputs import RunOutputs

PRIORITY = 10


def _fifo_permitted() -> bool:
    if not hasattr(os, "sched_setscheduler"):
        return False
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(1))
    except PermissionError:
        return False
    os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
    return True


def _policy(tid: int) -> tuple[int, int]:
    return os.sched_getscheduler(tid), os.sched_getparam(tid).sched_priority


@pytest.mark.skipif(not _fifo_permitted(), reason="SCHED_FIFO needs root or CAP_SYS_NICE")
def test_the_loop_and_python_threads_go_real_time_and_nothing_else(tmp_path):
    config = parse_hw_config(
        {
            "bus": {"interface": "virtual", "channel": f"sched-{uuid.uuid4().hex[:8]}"},
            "imu": {"source": "virtual", "gyro_noise_rad_s": 0.0},
            "motor": {"watchdog_timeout_s": 0.1, "velocity_noise_rad_s": 0.0},
            "control": {"rate_hz": 50.0, "deadline_margin_s": 0.012, "realtime_priority": 10},
            "virtual": {"plant": "pinned"},
        }
    )
    before = process_thread_ids()
    stream = rr.RecordingStream("acromonk_bt_test")  # a recording's native threads
    stream.save(tmp_path / "run.rrd")
    backend, device = open_virtual(config)
    try:
        backend.reset(InitialCondition(fixed_point=FixedPoint.B))
        python = {t.native_id for t in threading.enumerate()}
        for tid in python:
            assert _policy(tid) == (os.SCHED_FIFO, PRIORITY)
        native = process_thread_ids() - python - before
        assert native, "the recording started no native thread to leave alone"
        for tid in native:
            assert _policy(tid)[0] == os.SCHED_OTHER
        # the plant's physics never holds a tick off; it still runs ahead of other work
        assert _policy(device.plant.pid) == (os.SCHED_FIFO, PRIORITY - 1)
    finally:
        backend.close()
        stream.disconnect()
    assert _policy(threading.get_native_id()) == (os.SCHED_OTHER, 0)
    assert plant_priority(1) == 0 and plant_priority(0) == 0


def test_a_hardware_run_without_a_viewer_is_recorded_after_the_run(tmp_path):
    """No worker thread shares the loop's GIL during the run; every tick is still recorded."""
    outputs = RunOutputs.create(tmp_path, record=True, simulated=False)
    tree = tmp_path / "swing.yaml"
    tree.write_text(
        "start: {fixed_point: B, support_bar: 1, support: hook_1}\n"
        "root: {swing: {behavior: BF, controller: pd}}\n",
        encoding="utf-8",
    )
    mission = load_mission(tree)
    model = RobotModel()
    backend = PinnedBackend(model, mission.ladder)
    recorder = outputs.recorder(backend)
    assert recorder is not None and recorder.flush_period_s is None
    runner = Runner(
        mission, backend, ImuPassThrough(model), model, max_time_s=1.0, recorder=recorder
    )
    threads = []
    real_tick = runner.tick

    def tick(frame, u_prev_nm):
        threads.append({t.name for t in threading.enumerate()})
        return real_tick(frame, u_prev_nm)

    runner.tick = tick
    result = runner.run()  # the runner calls recorder.finish
    outputs.stream.disconnect()
    assert all("rerun-recorder" not in names for names in threads)
    assert recorder._sent == result.log.n  # finish sent every tick
    simulated = RunOutputs.create(tmp_path, record=True, simulated=True)
    assert simulated.recorder(backend).flush_period_s == 0.25  # the sim streams as it runs
    simulated.stream.disconnect()
