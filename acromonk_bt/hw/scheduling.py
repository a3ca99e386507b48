"""Real-time scheduling for the control loop: ``control.realtime_priority`` in the config.

A busy machine delays a normal process's threads by tens of milliseconds at a time; under
SCHED_FIFO they run as soon as they are ready. The backend names the threads to raise
(``HwBackend._loop_thread_ids``): a thread under SCHED_FIFO is not preempted by another of
its priority, so native threads that do other work (a recording's encoders) are left out.
Linux only, and
only with the right to (root, CAP_SYS_NICE or an ``ulimit -r`` of the priority); otherwise
the run goes on with normal scheduling and says so once (the deadline monitor still stops
a late tick).
"""

from __future__ import annotations

import logging
import os
from collections.abc import Iterable
from pathlib import Path

log = logging.getLogger(__name__)

_TASKS = Path("/proc/self/task")


def process_thread_ids() -> set[int]:
    """The native ids of this process's threads (Linux; elsewhere none)."""
    return {int(task.name) for task in _TASKS.iterdir()} if _TASKS.is_dir() else set()


def _set(thread_ids: Iterable[int], policy: int, priority: int) -> None:
    for tid in thread_ids:
        try:
            os.sched_setscheduler(tid, policy, os.sched_param(priority))
        except ProcessLookupError:  # the thread ended meanwhile
            continue


def raise_to_realtime(priority: int, what: str, thread_ids: Iterable[int] = (0,)) -> bool:
    """The threads ``thread_ids`` (native ids; 0: the calling one) under SCHED_FIFO at
    ``priority`` (1-99); threads they start inherit it. False, with one warning, where
    that is not allowed."""
    if priority <= 0:
        return False
    if not hasattr(os, "sched_setscheduler"):
        log.warning("%s: real-time priority %d needs Linux; normal scheduling", what, priority)
        return False
    thread_ids = tuple(thread_ids)
    try:
        _set(thread_ids, os.SCHED_FIFO, priority)
    except PermissionError:
        log.warning(
            "%s: real-time priority %d is not permitted (needs root, CAP_SYS_NICE or "
            "ulimit -r %d); normal scheduling",
            what,
            priority,
            priority,
        )
        _set(thread_ids, os.SCHED_OTHER, 0)
        return False
    return True


def back_to_normal(thread_ids: Iterable[int] = (0,)) -> None:
    """The threads ``thread_ids`` back under normal scheduling."""
    _set(thread_ids, os.SCHED_OTHER, 0)
