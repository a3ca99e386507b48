"""How long `acromonk tree validate` takes to refuse hostile files (target: < 1 s for a file
up to 1 MB, issue 14) and to accept the shipped missions; prints one table.

Each case runs in-process (``acromonk_bt.cli.main``), the median of ``--repeat`` runs after
one warm-up (imports, the robot model), stderr discarded. The large files are written to a
temporary folder.

Run: .venv/bin/python benchmarks/bench_loader.py [--repeat N]
"""

from __future__ import annotations

import argparse
import contextlib
import io
import statistics
import tempfile
import time
from pathlib import Path

from acromonk_bt.behaviors.limits import MAX_FILE_BYTES
from acromonk_bt.cli import main
from acromonk_bt.commands.common import print_table
from acromonk_bt.resources import resource_path

TARGET_S = 1.0  # issue 14: a refusal of a file up to 1 MB
HOSTILE = Path(__file__).resolve().parent.parent / "tests" / "data" / "hostile"


def _big_files(folder: Path) -> dict[str, Path]:
    """Files near and over the size limit, each refused for a different reason."""
    many_nodes = "".join(f"      - idle: {{duration_s: {i % 7}}}\n" for i in range(40_000))
    text = "root:\n  sequence:\n    memory: true\n    children:\n" + many_nodes
    cases = {
        "1 MB of small nodes": text[: MAX_FILE_BYTES - 100].rsplit("\n", 1)[0] + "\n",
        "1 MB comment, error at the end": "# " + "x" * (MAX_FILE_BYTES - 200) + "\nrooot: {}\n",
        "1 MB string value": "name: '" + "y" * (MAX_FILE_BYTES - 200) + "'\nroot: {}\n",
        "1 MB flow list of 0.1 s idles": "root: {sequence: {memory: true, children: ["
        + ", ".join(["{idle: {duration_s: 0.1}}"] * 36_000)[: MAX_FILE_BYTES - 200]
        + "]}}\n",
        "10 MB file": "root: {idle: {duration_s: 1}}\n" + "# padding\n" * 1_000_000,
    }
    paths = {}
    for name, body in cases.items():
        path = folder / (name.replace(" ", "_").replace(",", "") + ".yaml")
        path.write_text(body, encoding="utf-8")
        paths[name] = path
    return paths


def _time(path: Path, repeat: int) -> tuple[float, int]:
    times, code = [], 0
    for _ in range(repeat):
        with contextlib.redirect_stderr(io.StringIO()), contextlib.redirect_stdout(io.StringIO()):
            start = time.perf_counter()
            code = main(["tree", "validate", str(path)])
            times.append(time.perf_counter() - start)
    return statistics.median(times), code


def main_() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    cases = {
        f"hostile/{name}": HOSTILE / f"{name}.yaml"
        for name in (
            "billion_laughs",
            "alias_recursive",
            "nesting_3000_flow",
            "subtree_chain_600",
            "subtree_doubling_30",
            "subtree_doubling_12",
            "too_many_yaml_nodes",
            "plan_binary",
        )
    }
    cases.update({f"trees/{p.name}": p for p in sorted(resource_path("trees").glob("*.yaml"))})
    with tempfile.TemporaryDirectory() as folder:
        cases.update(_big_files(Path(folder)))
        _time(cases["trees/single_bf.yaml"], 1)  # warm-up: imports and the robot model
        rows = []
        for name, path in cases.items():
            median_s, code = _time(path, args.repeat)
            size_kb = path.stat().st_size / 1e3
            refused = code == 2
            verdict = (
                "-" if not refused or size_kb > 1e3 else ("ok" if median_s < TARGET_S else "SLOW")
            )
            rows.append(
                [
                    name,
                    f"{size_kb:.1f}",
                    "refused" if refused else f"exit {code}",
                    f"{median_s * 1e3:.0f}",
                    verdict,
                ]
            )
    print_table(["file", "kB", "result", "median ms", f"refusal < {TARGET_S:g} s"], rows)


if __name__ == "__main__":
    main_()
