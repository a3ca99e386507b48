"""The hardware backend's CAN log: one CSV row per CAN cycle, flushed as it is written.

(The runner's per-tick arrays are ``runner.TickLog``; this is the backend's own file.)

A run that ends in a stop leaves a complete file: every tick up to the fault, then one row
whose ``event`` column holds the reason.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import TextIO

COLUMNS = (
    "tick",
    "time_s",
    "torque_request_nm",
    "torque_sent_nm",
    "elbow_pos_rad",
    "elbow_vel_rad_s",
    "elbow_torque_nm",
    "mode",
    "fault",
    "imu_gyro_z_rad_s",
    "valid",
    "late_s",  # how late the tick's command went out against its schedule
    "cycle_s",
    "event",
)


class CanLog:
    """Append-only CSV at ``path`` (None: log nothing)."""

    def __init__(self, path: str | Path | None) -> None:
        self.path = Path(path) if path is not None else None
        self._file: TextIO | None = None
        if self.path is not None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._file = self.path.open("w", newline="", encoding="utf-8")
            self._writer = csv.writer(self._file)
            self._writer.writerow(COLUMNS)
            self._file.flush()

    def row(self, **values: object) -> None:
        if self._file is None:
            return
        self._writer.writerow([_fmt(values.get(name, "")) for name in COLUMNS])
        self._file.flush()

    def close(self) -> None:
        if self._file is not None:
            self._file.close()
            self._file = None


def _fmt(value: object) -> object:
    if isinstance(value, float):
        return "nan" if math.isnan(value) else f"{value:.6g}"
    return value
