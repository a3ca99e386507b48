"""``acromonk view PATH``: open a run's rerun recording in the viewer, or summarise it."""

from __future__ import annotations

import argparse
import subprocess
from pathlib import Path

from acromonk_bt.commands.common import print_table
from acromonk_bt.errors import UsageError
from acromonk_bt.viz.outputs import RECORDING_NAME, viewer_executable


def register(sub: argparse._SubParsersAction, help_text: str) -> None:
    parser = sub.add_parser(
        "view",
        help=help_text,
        description="Open a recording written by `acromonk run` in the rerun viewer. PATH is "
        "the .rrd file or its run folder. --stats prints its entities instead (no viewer).",
    )
    parser.add_argument("path", type=Path, metavar="PATH", help="recording.rrd or a run folder")
    parser.add_argument(
        "--stats", action="store_true", help="print each entity's rows and timelines and exit"
    )
    parser.set_defaults(func=view)


def resolve_recording(path: Path) -> Path:
    """The .rrd behind ``path`` (a file, or a run folder holding ``recording.rrd``)."""
    target = path / RECORDING_NAME if path.is_dir() else path
    if not target.is_file():
        hint = "run `acromonk run` first" if path.is_dir() else "pass a .rrd file or a run folder"
        raise UsageError(str(target), "no such recording", hint)
    return target


def entity_rows(path: Path) -> dict[str, tuple[int, tuple[str, ...]]]:
    """Per entity: rows logged on timelines, and the timelines' names (static rows left out)."""
    from rerun.chunk import RrdReader

    try:
        chunks = RrdReader(path).stream().to_chunks()
    except (RuntimeError, ValueError) as exc:
        raise UsageError(str(path), f"not a readable rerun recording ({exc})") from None
    rows: dict[str, tuple[int, tuple[str, ...]]] = {}
    for chunk in chunks:
        if chunk.is_static or chunk.entity_path.startswith("/__"):
            continue
        count, timelines = rows.get(chunk.entity_path, (0, ()))
        names = tuple(sorted(set(timelines) | set(chunk.timeline_names)))
        rows[chunk.entity_path] = (count + chunk.num_rows, names)
    return rows


def view(args: argparse.Namespace) -> int:
    path = resolve_recording(args.path)
    rows = entity_rows(path)  # also checks that it is a recording before a viewer opens
    if args.stats:
        print(f"{path}: {len(rows)} entities")
        print_table(
            ["entity", "rows", "timelines"],
            [[name, str(n), ", ".join(t)] for name, (n, t) in sorted(rows.items())],
        )
        return 0
    return subprocess.call([str(viewer_executable()), str(path)])
