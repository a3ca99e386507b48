"""Recorded runs as per-tick arrays: our runner's tick logs and the authors' robot logs.

Our format (``acromonk run --log``) is one CSV row per control tick, in the pinned
convention of the tick's support. The authors' logs (``upstream/hardware/*.csv``) are read
as they are: their columns keep the authors' sign convention, which no metric depends on.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from acromonk_bt.atomic import atomic_write
from acromonk_bt.errors import UsageError
from acromonk_bt.metrics import JointErrors, Metrics, compute_metrics, joint_errors
from acromonk_bt.runner import TickLog

FORMATS = ("acromonk", "upstream")
ACROMONK_COLUMNS = (
    "time_s",
    "q1",
    "q2",
    "dq1",
    "dq2",
    "q1_des",
    "q2_des",
    "dq1_des",
    "dq2_des",
    "u_des_nm",
    "u_cmd_nm",
    "elbow_torque_nm",
    "elbow_vel_rad_s",
    "support",
    "bar",
    "swing",
)
# Our name for each column the authors' logs carry, with the names of its older variant
# (FB_pd_1x_.csv: no "_store" suffix, no commanded torque). Optional columns may be absent.
UPSTREAM_COLUMNS = {
    "time_s": ("meas_time",),
    "q1": ("shoulder_meas_pos",),
    "q2": ("elbow_meas_pos",),
    "dq1": ("shoulder_meas_vel",),
    "dq2": ("elbow_meas_vel",),
    "q1_des": ("shoulder_des_pos_store", "shoulder_des_pos"),
    "q2_des": ("elbow_des_pos_store", "elbow_des_pos"),
    "dq1_des": ("shoulder_des_vel_store", "shoulder_des_vel"),
    "dq2_des": ("elbow_des_vel_store", "elbow_des_vel"),
    "elbow_torque_nm": ("elbow_meas_tau",),
}
UPSTREAM_OPTIONAL = {
    "u_des_nm": ("elbow_des_tau_store", "elbow_des_tau"),
    "u_cmd_nm": ("elbow_cmd_tau",),
    "flag": ("state_machine_flag",),
}
UPSTREAM_SWING_FLAG = 1  # state_machine_flag: 0 release, 1 swing, 2 catch, 3 recovery


@dataclass(frozen=True, eq=False)
class RunLog:
    """A recorded run. Arrays have one entry per tick (n,) or (n, 4).

    Attributes:
        path: where it was read from.
        fmt: "acromonk" or "upstream".
        time_s: the log's clock (it starts when the controller starts).
        x, x_des: measured/estimated and desired [q1, q2, dq1, dq2]; x_des NaN without a plan.
        torque_nm: measured elbow torque.
        torque_des_nm: the plan's torque (ours); the authors' logs carry none (NaN).
        torque_cmd_nm: the torque sent to the motor.
        elbow_vel_rad_s: measured elbow rate (same convention as ``torque_nm``).
        swing: index of the swing each tick belongs to, -1 between swings.
        support: 1 (hook_1) or 2 (hook_2) per tick; 0 where the log does not say.
    """

    path: Path
    fmt: str
    time_s: np.ndarray
    x: np.ndarray
    x_des: np.ndarray
    torque_nm: np.ndarray
    torque_des_nm: np.ndarray
    torque_cmd_nm: np.ndarray
    elbow_vel_rad_s: np.ndarray
    swing: np.ndarray
    support: np.ndarray

    @property
    def n_swings(self) -> int:
        return int(self.swing.max()) + 1 if self.swing.size else 0

    @property
    def duration_s(self) -> float:
        """The log's last timestamp: its clock starts when the controller starts."""
        return float(self.time_s[-1])

    def metrics(self, mask: np.ndarray | None = None) -> Metrics:
        """Table IV metrics over ``mask`` (all ticks by default), as the runner computes them."""
        return compute_metrics(
            self.time_s,
            self.x[:, 1],
            self.elbow_vel_rad_s,
            self.torque_nm,
            self.x_des[:, 1],
            self.x_des[:, 3],
            self.torque_des_nm,
            mask,
        )

    def joint_errors(self) -> JointErrors:
        """The paper's "Average RMS Error" (both joints; torque against the command)."""
        return joint_errors(self.x, self.x_des, self.torque_nm, self.torque_cmd_nm)

    def report(self) -> dict:
        """``acromonk metrics --json``: the run report's ``totals`` keys, plus the paper's."""
        totals = self.metrics().as_dict()
        totals["duration_s"] = self.duration_s
        return {
            "file": str(self.path),
            "format": self.fmt,
            "swings": self.n_swings,
            "totals": totals,
            "per_swing": [self.metrics(self.swing == i).as_dict() for i in range(self.n_swings)],
            "table_iv": self.joint_errors().as_dict(),
        }


def swing_index(in_swing: np.ndarray) -> np.ndarray:
    """Number the contiguous runs of True in ``in_swing`` 0, 1, ...; -1 elsewhere."""
    in_swing = np.asarray(in_swing, dtype=bool)
    starts = in_swing & ~np.concatenate([[False], in_swing[:-1]])
    index = np.cumsum(starts) - 1
    return np.where(in_swing, index, -1).astype(np.int32)


def detect_format(path: Path, header: list[str]) -> str:
    if "meas_time" in header:
        return "upstream"
    if "time_s" in header and "u_cmd_nm" in header:
        return "acromonk"
    raise UsageError(
        str(path),
        "neither our tick log (time_s, u_cmd_nm, ...) nor an authors' robot log (meas_time, ...)",
        "give a file from 'acromonk run --log' or upstream/hardware/*.csv",
    )


def _read_table(path: Path) -> tuple[list[str], np.ndarray]:
    try:
        with path.open(encoding="utf-8", newline="") as handle:
            rows = list(csv.reader(handle))
    except OSError as exc:
        raise UsageError(str(path), f"cannot read the log ({exc.strerror})") from None
    except UnicodeDecodeError:
        raise UsageError(str(path), "not a text CSV file") from None
    if not rows:
        raise UsageError(str(path), "the file is empty", "give a CSV log with a header row")
    header = [name.strip() for name in rows[0]]
    body = [r for r in rows[1:] if r]
    if not body:
        raise UsageError(str(path), "the log has a header but no rows")
    if any(len(r) != len(header) for r in body):
        raise UsageError(str(path), "rows and header have different numbers of columns")
    try:
        return header, np.array([[float(v) for v in r] for r in body])
    except ValueError as exc:
        raise UsageError(str(path), f"non-numeric value ({exc})") from None


def _columns(path: Path, fmt: str, header: list[str], table: np.ndarray) -> dict[str, np.ndarray]:
    """Our column names -> arrays; optional upstream columns absent are left out."""
    index = {name: i for i, name in enumerate(header)}
    if fmt == "acromonk":
        wanted = {name: (name,) for name in ACROMONK_COLUMNS}
        optional: dict[str, tuple[str, ...]] = {}
    else:
        wanted, optional = UPSTREAM_COLUMNS, UPSTREAM_OPTIONAL
    columns, missing = {}, []
    for ours, names in (*wanted.items(), *optional.items()):
        found = next((n for n in names if n in index), None)
        if found is not None:
            columns[ours] = table[:, index[found]]
        elif ours in wanted:
            missing.append(names[0])
    if missing:
        raise UsageError(
            str(path), f"not a {fmt} log: missing column(s) {', '.join(missing)}", "check --format"
        )
    time_s = columns["time_s"]
    if not np.all(np.isfinite(time_s)) or np.any(np.diff(time_s) < 0.0):
        raise UsageError(str(path), "the time column is not finite and non-decreasing")
    return columns


def read_log(path: str | Path, fmt: str | None = None) -> RunLog:
    """Read a run log; ``fmt`` None detects it from the header."""
    path = Path(path)
    if fmt is not None and fmt not in FORMATS:
        raise UsageError(f"--format {fmt}", "unknown log format", "acromonk or upstream")
    header, table = _read_table(path)
    fmt = fmt if fmt is not None else detect_format(path, header)
    c = _columns(path, fmt, header, table)
    n = c["time_s"].size
    nan = np.full(n, math.nan)
    x_des = np.column_stack([c[k] for k in ("q1_des", "q2_des", "dq1_des", "dq2_des")])
    if fmt == "acromonk":
        swing, support = c["swing"].astype(np.int32), c["support"].astype(np.int8)
    else:
        flag = c.get("flag")
        in_swing = flag == UPSTREAM_SWING_FLAG if flag is not None else np.isfinite(x_des[:, 1])
        swing, support = swing_index(in_swing), np.zeros(n, dtype=np.int8)
    return RunLog(
        path=path,
        fmt=fmt,
        time_s=c["time_s"],
        x=np.column_stack([c[k] for k in ("q1", "q2", "dq1", "dq2")]),
        x_des=x_des,
        torque_nm=c["elbow_torque_nm"],
        torque_des_nm=c.get("u_des_nm", nan),
        torque_cmd_nm=c.get("u_cmd_nm", nan),
        elbow_vel_rad_s=c["dq2"] if fmt == "upstream" else c["elbow_vel_rad_s"],
        swing=swing,
        support=support,
    )


def write_tick_log(path: str | Path, log: TickLog) -> None:
    """Write the runner's ``TickLog`` as our CSV format, atomically (temp file, rename)."""
    path = Path(path)
    n = log.n
    table = np.column_stack(
        [
            log.time_s[:n],
            log.x[:n],
            log.x_des[:n],
            log.u_des_nm[:n],
            log.u_cmd_nm[:n],
            log.elbow_torque_nm[:n],
            log.elbow_vel_rad_s[:n],
            log.support[:n],
            log.bar[:n],
            log.swing[:n],
        ]
    )
    with atomic_write(path, newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(ACROMONK_COLUMNS)
        for row in table:
            writer.writerow([repr(float(v)) for v in row[:-3]] + [int(v) for v in row[-3:]])
