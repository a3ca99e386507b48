"""Argument helpers and table printing shared by the sub-commands."""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from pathlib import Path

from acromonk_bt.errors import UsageError
from acromonk_bt.ladder import Ladder
from acromonk_bt.resources import default_urdf


def add_model_argument(parser: argparse.ArgumentParser) -> None:
    """``--model PATH``: the robot URDF, the measured robot by default."""
    parser.add_argument(
        "--model",
        type=Path,
        default=default_urdf(),
        metavar="PATH",
        help="robot URDF (default: the measured models/urdf/acromonk.urdf)",
    )


def print_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> None:
    """Print rows as an aligned plain-text table."""
    widths = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]
    line = "  ".join("-" * w for w in widths)
    print("  ".join(str(h).ljust(w) for h, w in zip(header, widths, strict=False)))
    print(line)
    for row in rows:
        print("  ".join(str(c).ljust(w) for c, w in zip(row, widths, strict=False)))


def parse_ladder(text: str) -> Ladder:
    """``--ladder 0,0.34,0.68``: bar positions in metres."""
    try:
        positions = tuple(float(v) for v in text.split(","))
    except ValueError:
        raise UsageError(
            f"--ladder {text}", "not a list of numbers", "e.g. --ladder 0,0.34,0.68,1.02"
        ) from None
    if len(positions) < 2 or not all(math.isfinite(y) for y in positions):
        raise UsageError(f"--ladder {text}", "needs at least two finite bar positions")
    return Ladder(positions, where="--ladder")
