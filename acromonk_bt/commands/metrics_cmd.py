"""``acromonk metrics``: the paper's Table IV metrics of a recorded run (ours or the robot's)."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from acromonk_bt.cli import EXIT_OK
from acromonk_bt.commands.common import print_table
from acromonk_bt.eval.logs import FORMATS, read_log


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


def _fmt(value: float | None, digits: int = 3) -> str:
    return "-" if value is None or math.isnan(value) else f"{value:.{digits}f}"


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
            ["max |tau|", _fmt(t["max_torque_nm"]), "N m"],
            ["energy (signed elbow work)", _fmt(t["energy_j"]), "J"],
            ["transport duration", _fmt(t["duration_s"]), "s"],
            ["swings", str(report["swings"]), ""],
            ["RMS elbow pos error", _fmt(t["rms_pos_rad"]), "rad"],
            ["RMS elbow vel error", _fmt(t["rms_vel_rad_s"]), "rad/s"],
            ["RMS torque error vs plan", _fmt(t["rms_torque_nm"]), "N m"],
            ["Table IV avg RMS pos (both joints)", _fmt(paper["rms_pos_rad"]), "rad"],
            ["Table IV avg RMS vel (both joints)", _fmt(paper["rms_vel_rad_s"]), "rad/s"],
            ["Table IV RMS torque (meas - cmd)", _fmt(paper["rms_torque_nm"]), "N m"],
        ],
    )
    return EXIT_OK
