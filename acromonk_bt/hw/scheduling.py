"""Real-time scheduling for the control process: ``control.realtime_priority`` in the config.

A busy machine delays a normal process's threads by tens of milliseconds at a time; under
SCHED_FIFO they run as soon as they are ready. Every thread of the process is raised, not
only the loop's: they share the GIL, and a thread holding it at normal priority would
stall the loop behind the machine's other work. Linux only, and only with the right to
(root, CAP_SYS_NICE or an ``ulimit -r`` of the priority); otherwise the run goes on with
normal scheduling and says so once (the deadline monitor still stops a late tick).
"""

from __future__ import annotations

import logging
import os
from pathlib import Path

log = logging.getLogger(__name__)

_TASKS = Path("/proc/self/task")


def _threads() -> list[int]:
    return [int(task.name) for task in _TASKS.iterdir()] if _TASKS.is_dir() else [0]


def _set_all(policy: int, priority: int) -> None:
    for tid in _threads():
        try:
            os.sched_setscheduler(tid, policy, os.sched_param(priority))
        except ProcessLookupError:  # the thread ended meanwhile
            continue


def raise_to_realtime(priority: int, what: str) -> bool:
    """Every thread of this process under SCHED_FIFO at ``priority`` (1-99); threads they
    start inherit it. False, with one warning, where that is not allowed."""
    if priority <= 0:
        return False
    if not hasattr(os, "sched_setscheduler"):
        log.warning("%s: real-time priority %d needs Linux; normal scheduling", what, priority)
        return False
    try:
        _set_all(os.SCHED_FIFO, priority)
    except PermissionError:
        log.warning(
            "%s: real-time priority %d is not permitted (needs root, CAP_SYS_NICE or "
            "ulimit -r %d); normal scheduling",
            what,
            priority,
            priority,
        )
        _set_all(os.SCHED_OTHER, 0)
        return False
    return True


def back_to_normal() -> None:
    """Every thread of this process back under normal scheduling."""
    _set_all(os.SCHED_OTHER, 0)
