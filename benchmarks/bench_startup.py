"""Start-up: wall time of ``acromonk --help`` and time to the first tick of
``acromonk run --no-record`` (forward_5x, PD, the EKF), before and after issue 17, in one
run, interleaved.

"before" is the code of a baseline commit (default: the commit issue 17 was measured on),
exported with ``git archive`` into a temporary folder (no worktree, nothing checked out
here) and run with the same interpreter; "after" is this checkout. Each command runs in a
fresh process from its tree's root, so that tree's ``acromonk_bt`` is the one imported.
The first tick is timed from just before the process is started to the first call of
``Runner.tick`` (the child reports it and exits). Both trees are measured with an empty TVLQR
gain cache (a first run on a machine: the recovery plans' gains are solved) and with the
cache the previous run left (every later run); the cache is a temporary XDG_CACHE_HOME.

Run: .venv/bin/python benchmarks/bench_startup.py [--baseline REV] [--repeats N]
"""

from __future__ import annotations

import argparse
import io
import os
import resource
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BASELINE = "1b5c01a"  # main when issue 17 was filed (0dd68ff plus the lock file)
TARGET_HELP_S = 0.3
TARGET_FIRST_TICK_S = 1.0

_FIRST_TICK = """
import os, sys, time
start = float(os.environ["BENCH_START"])
from acromonk_bt import runner
def first_tick(self, frame, u_prev_nm):
    print(f"FIRST_TICK {time.time() - start:.4f}", flush=True)
    os._exit(0)
runner.Runner.tick = first_tick
from acromonk_bt.viz import outputs
if hasattr(outputs.RunOutputs, "prepare_figures"):  # its process starts with the loop: none
    outputs.RunOutputs.prepare_figures = lambda self: None  # left behind by os._exit
from acromonk_bt.cli import main
sys.exit(main(["run", "--no-record", "--runs-dir", sys.argv[1]]))
"""


def export(rev: str, folder: Path) -> Path:
    """The tree of ``rev`` under ``folder`` (git archive: no worktree, no checkout)."""
    data = subprocess.run(
        ["git", "-C", str(ROOT), "archive", "--format=tar", rev],
        check=True,
        capture_output=True,
    ).stdout
    with tarfile.open(fileobj=io.BytesIO(data)) as tar:
        tar.extractall(folder, filter="data")
    return folder


def child_env(cache: Path) -> dict[str, str]:
    """A measured child's environment: this one's without PYTHONPATH (each tree imports its
    own acromonk_bt), ``cache`` as the user cache, and bytecode written and read under
    ``cache``'s parent (``pycache``): an installed package has its modules compiled, a
    clone after its first run too, so that PYTHONDONTWRITEBYTECODE in the shell does not
    make every measured run compile the package's ~60 modules from source."""
    drop = ("PYTHONPATH", "PYTHONDONTWRITEBYTECODE")
    env = {k: v for k, v in os.environ.items() if k not in drop}
    env["XDG_CACHE_HOME"] = str(cache)
    env["PYTHONPYCACHEPREFIX"] = str(cache.parent / "pycache")
    env["MPLBACKEND"] = "Agg"
    return env


def compile_tree(tree: Path, cache: Path) -> None:
    """Compile ``tree``'s package into the bytecode folder ``child_env(cache)`` reads."""
    subprocess.run(
        [sys.executable, "-m", "compileall", "-q", str(tree / "acromonk_bt")],
        env=child_env(cache),
        check=True,
        capture_output=True,
    )


def _children_cpu_s() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def help_time(tree: Path, cache: Path) -> tuple[float, float]:
    """(wall s, CPU s) of ``python -m acromonk_bt.cli --help`` in ``tree``."""
    cpu = _children_cpu_s()
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "acromonk_bt.cli", "--help"],
        cwd=tree,
        env=child_env(cache),
        check=True,
        capture_output=True,
    )
    return time.perf_counter() - start, _children_cpu_s() - cpu


def first_tick_time(tree: Path, cache: Path, runs: Path) -> tuple[float, float]:
    """(wall s, CPU s) from starting ``acromonk run --no-record`` in ``tree`` to its first
    tick (the child exits there)."""
    cpu = _children_cpu_s()
    env = child_env(cache)
    env["BENCH_START"] = repr(time.time())
    out = subprocess.run(
        [sys.executable, "-c", _FIRST_TICK, str(runs)],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
    )
    for line in out.stdout.splitlines():
        if line.startswith("FIRST_TICK "):
            return float(line.split()[1]), _children_cpu_s() - cpu
    raise RuntimeError(f"no first tick in {tree}: {out.stderr.strip()[-500:]}")


def interpreter_time() -> float:
    start = time.perf_counter()
    subprocess.run([sys.executable, "-c", "pass"], check=True)
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default=BASELINE, help=f"before (default {BASELINE})")
    parser.add_argument("--repeats", type=int, default=3, help="runs per figure (median)")
    args = parser.parse_args()
    names = ("help before", "help after", "tick before", "tick before warm")
    samples: dict[str, list[tuple[float, float]]] = {
        k: [] for k in (*names, "tick cold", "tick warm")
    }
    python_s = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        before = export(args.baseline, tmp_path / "before")
        runs = tmp_path / "runs"
        runs.mkdir()
        for tree in (before, ROOT):
            compile_tree(tree, tmp_path / "before-cache")  # the bytecode of every cache
        for i in range(args.repeats):
            python_s.append(interpreter_time())
            cold = tmp_path / f"cold{i}"
            samples["help before"].append(help_time(before, tmp_path / "before-cache"))
            samples["help after"].append(help_time(ROOT, cold))
            before_cold = tmp_path / f"before-cold{i}"  # a baseline with a gain cache: both
            samples["tick before"].append(first_tick_time(before, before_cold, runs))
            samples["tick before warm"].append(first_tick_time(before, before_cold, runs))
            samples["tick cold"].append(first_tick_time(ROOT, cold, runs))
            samples["tick warm"].append(first_tick_time(ROOT, cold, runs))  # cold's cache
    med = {k: statistics.median(w for w, _ in v) for k, v in samples.items()}
    cpu = {k: statistics.median(c for _, c in v) for k, v in samples.items()}
    print(
        f"start-up, median of {args.repeats} interleaved runs; before = {args.baseline} "
        f"(git archive), after = this checkout; load average {os.getloadavg()[0]:.2f} on "
        f"{os.cpu_count()} CPUs; `python -c pass` takes {statistics.median(python_s):.2f} s"
    )
    rows = [
        ("acromonk --help", "help before", None, "help after", None, TARGET_HELP_S),
        (
            "acromonk run: first tick",
            "tick before",
            "tick before warm",
            "tick cold",
            "tick warm",
            TARGET_FIRST_TICK_S,
        ),
    ]
    print(
        "wall s (CPU s of the process); 'first run' has an empty gain cache, 'cached' the one "
        "the first run left (a baseline without a cache solves every time)"
    )
    header = ("figure", "before, first run", "before, cached", "after, first run")
    header += ("after, cached", "target s")
    widths = (24, 17, 14, 16, 13, 8)
    print("  ".join(h.ljust(w) for h, w in zip(header, widths, strict=True)))
    print("  ".join("-" * w for w in widths))

    def cell(key: str | None) -> str:
        return "-" if key is None else f"{med[key]:.2f} ({cpu[key]:.2f})"

    for name, old, old_warm, new, warm, target in rows:
        cells = (name, cell(old), cell(old_warm), cell(new), cell(warm), f"{target:.1f}")
        print("  ".join(c.ljust(w) for c, w in zip(cells, widths, strict=True)))
    ok_help = med["help after"] <= TARGET_HELP_S
    ok_tick = med["tick warm"] <= TARGET_FIRST_TICK_S
    ok_cold = med["tick cold"] <= TARGET_FIRST_TICK_S
    print(
        f"--help {'OK' if ok_help else 'ABOVE TARGET'}; first tick with the gains cached "
        f"{'OK' if ok_tick else 'ABOVE TARGET'}, on a first run (cold cache) "
        f"{'OK' if ok_cold else 'ABOVE TARGET'}"
    )
    return 0 if ok_help and ok_tick and ok_cold else 1


if __name__ == "__main__":
    raise SystemExit(main())
