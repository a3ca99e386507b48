"""The host's hold on this machine's CPUs (steal time), so a late tick names its cause.

On a virtual machine the hypervisor can stop every vCPU at once: a host that throttles the
VM's CPU quota (the virtual robot's, while a neighbour writes to disk) stops it for 10-30 ms,
the loop and everything else in it alike, and no scheduling inside the guest can beat that.
The guest's kernel counts that time as steal, per CPU, in ``/proc/stat``. A deadline stop
reports how much there was since the last sample, so a stopped machine is told apart from a
late loop; bare metal (the robot's Raspberry Pi) has none and the reason reads as before.
"""

from __future__ import annotations

import os
from pathlib import Path

PROC_STAT = Path("/proc/stat")
_STEAL_FIELD = 8  # "cpuN user nice system idle iowait irq softirq steal ..."
_READ_BYTES = 1 << 16


class StealClock:
    """Per-CPU steal time in seconds from ``path``; ``read()`` is None where there is none
    (not Linux, no ``/proc``). One read costs ~30 us: sample it, not every tick."""

    def __init__(self, path: Path = PROC_STAT) -> None:
        self._tick_s = 1.0 / os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 0.01
        try:
            self._fd: int | None = os.open(path, os.O_RDONLY)
        except OSError:
            self._fd = None

    def read(self) -> tuple[float, ...] | None:
        """Each CPU's steal time since boot, s (to the kernel's 10 ms clock tick)."""
        if self._fd is None:
            return None
        try:
            text = os.pread(self._fd, _READ_BYTES, 0).decode("ascii", "replace")
        except OSError:
            return None
        steal = []
        for line in text.splitlines()[1:]:  # the first line sums the CPUs
            fields = line.split()
            if not fields or not fields[0].startswith("cpu"):
                break
            if len(fields) > _STEAL_FIELD:
                steal.append(int(fields[_STEAL_FIELD]) * self._tick_s)
        return tuple(steal) or None

    def close(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None


def held_s(before: tuple[float, ...] | None, after: tuple[float, ...] | None) -> float:
    """The longest any CPU was held by the host between two readings (0 without them)."""
    if before is None or after is None or len(before) != len(after):
        return 0.0
    return max((b - a for a, b in zip(before, after, strict=True)), default=0.0)
