"""Real-time scheduling for the control process: ``control.realtime_priority`` in the config.

A busy machine delays a normal process's threads by tens of milliseconds at a time; under
SCHED_FIFO they run as soon as they are ready. Every Python thread of the process is
raised, not only the loop's: they share the GIL, and a thread holding it at normal priority
would stall the loop behind the machine's other work. Threads outside Python (rerun's
encoders and writers) stay where they are: under SCHED_FIFO their bulk work would hold a
core against the loop. Linux only, and only with the right to
(root, CAP_SYS_NICE or an ``ulimit -r`` of the priority); otherwise the run goes on with
normal scheduling and says so once (the deadline monitor still stops a late tick).
"""

from __future__ import annotations

import logging
import os
import threading

log = logging.getLogger(__name__)


def _threads() -> list[int]:
    """The kernel ids of this process's Python threads (the calling one included)."""
    ids = {threading.get_native_id()}
    ids.update(t.native_id for t in threading.enumerate() if t.native_id is not None)
    return sorted(ids)


def _set_all(policy: int, priority: int) -> None:
    for tid in _threads():
        try:
            os.sched_setscheduler(tid, policy, os.sched_param(priority))
        except ProcessLookupError:  # the thread ended meanwhile
            continue


def raise_to_realtime(priority: int, what: str) -> bool:
    """Every Python thread of this process under SCHED_FIFO at ``priority`` (1-99); threads
    they start inherit it. False, with one warning, where that is not allowed."""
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
    """Every Python thread of this process back under normal scheduling."""
    _set_all(os.SCHED_OTHER, 0)
