"""``acromonk metrics``: the paper's Table IV metrics of a recorded run (ours or the robot's)."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from acromonk_bt.cli import EXIT_OK
from acromonk_bt.commands.common import print_table
from acromonk_bt.eval.logs import FORMATS, read_log
from acromonk_bt.metrics import format_metric, metric_label, metric_unit


def register(sub: argparse._SubParsersAction, help_text: str) -> None:
    parser = sub.add_parser(
        "metrics",
        help=help_text,
        description="Print max |tau|, RMS tracking errors, signed elbow work "
        "(sum tau_k dq2_k (t_k+1 - t_k)), transport duration and number of swings of a log.",
    )
    parser.add_argument("file", type=Path, metavar="FILE", help="CSV log")
    parser.add_argument(
        "--format",
        choices=FORMATS,
        help="log format (default: detected from the header)",
    )
    parser.add_argument("--json", action="store_true", help="print the metrics as JSON")
    parser.set_defaults(func=run)


def _row(key: str, value: float | None, label: str | None = None) -> list[str]:
    """One metric's line; ``label`` names another quantity in the same unit (Table IV's)."""
    return [label or metric_label(key), format_metric(value), metric_unit(key)]


def run(args: argparse.Namespace) -> int:
    log = read_log(args.file, args.format)
    report = log.report()
    if args.json:
        print(json.dumps(report, indent=2))
        return EXIT_OK
    t, paper = report["totals"], report["table_iv"]
    print(f"{log.path} ({log.fmt} log, {log.time_s.size} ticks): {report['swings']} swing(s)")
    print_table(
        ["metric", "value", "unit"],
        [
            _row("max_torque_nm", t["max_torque_nm"]),
            _row("energy_j", t["energy_j"]),
            _row("duration_s", t["duration_s"]),
            ["swings", str(report["swings"]), ""],
            _row("rms_pos_rad", t["rms_pos_rad"]),
            _row("rms_vel_rad_s", t["rms_vel_rad_s"]),
            _row("rms_torque_nm", t["rms_torque_nm"]),
            _row("rms_pos_rad", paper["rms_pos_rad"], "Table IV avg RMS pos (both joints)"),
            _row("rms_vel_rad_s", paper["rms_vel_rad_s"], "Table IV avg RMS vel (both joints)"),
            _row("rms_torque_nm", paper["rms_torque_nm"], "Table IV RMS torque (meas - cmd)"),
        ],
    )
    return EXIT_OK
