"""Monte Carlo campaigns: many trials (``trial.py``) run in parallel (processes on this
machine, or a Ray cluster), their rows appended to ``results.csv`` as trials finish so an
interrupted campaign keeps what it ran.
"""

from __future__ import annotations

import concurrent.futures as cf
import csv
import logging
import math
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Generator, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from acromonk_bt.errors import UsageError
from acromonk_bt.eval.trial import (
    COMMAND_KEY,
    PAPER_RMS_KEYS,
    RESULT_COLUMNS,
    SWING_DURATION_KEY,
    Trial,
    run_trial,
)
from acromonk_bt.metrics import METRIC_KEYS


def _quiet_worker() -> None:
    """Workers leave Ctrl-C to the parent (which stops scheduling) and log only errors."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    logging.getLogger("acromonk_bt").setLevel(logging.ERROR)


_POLL_S = 0.2  # how soon a running campaign notices Ctrl-C between finished trials


@contextmanager
def _ctrl_c_stops(stop: threading.Event) -> Iterator[None]:
    """Ctrl-C sets ``stop`` instead of raising, so the campaign's loop (which polls it) stops
    scheduling and keeps what ran; a second Ctrl-C interrupts at once. Before, Ctrl-C raised
    KeyboardInterrupt wherever the main thread was, and under load (the fast suite at load
    4.7) one campaign ignored it and ran all its 200 trials: an interrupt raised inside a
    finalizer is printed and dropped by Python, one way that can happen. Left alone when
    this is not the main thread (no signals there) or Ctrl-C is ignored (a background job)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        yield
        return

    def first_ctrl_c(signum: int, frame: object) -> None:
        stop.set()
        signal.signal(signal.SIGINT, previous)

    previous = signal.signal(signal.SIGINT, first_ctrl_c)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _serial_results(trials: list[Trial], stop: threading.Event) -> Generator[dict, None, None]:
    """Trials one after another in this process, until ``stop`` (the running one finishes)."""
    for trial in trials:
        if stop.is_set():
            return
        yield run_trial(trial)


def _process_results(
    trials: list[Trial], jobs: int, stop: threading.Event
) -> Generator[dict, None, None]:
    """Rows as the trials finish. Once ``stop`` is set the queued trials are dropped and the
    running ones (at most one per worker) finish and are yielded."""
    executor = cf.ProcessPoolExecutor(max_workers=jobs, initializer=_quiet_worker)
    try:
        pending = {executor.submit(run_trial, t) for t in trials}
        while pending:
            done, pending = cf.wait(pending, timeout=_POLL_S, return_when=cf.FIRST_COMPLETED)
            for future in done:
                yield future.result()
            if stop.is_set():
                running = [f for f in pending if not f.cancel()]
                for future in cf.as_completed(running):
                    yield future.result()
                return
    finally:
        executor.shutdown(wait=True, cancel_futures=True)


def _ray_results(
    trials: list[Trial], address: str | None, stop: threading.Event
) -> Generator[dict, None, None]:
    """Rows as the cluster's trials finish; once ``stop`` is set the rest are cancelled."""
    try:
        import ray
    except ImportError:
        raise UsageError(
            "--executor ray",
            "Ray is not installed",
            "pip install 'acromonk_bt[cluster]', or use --executor process",
        ) from None
    ray.init(address=address, ignore_reinit_error=True, log_to_driver=False)
    remote = ray.remote(run_trial)
    pending = [remote.remote(t) for t in trials]
    try:
        while pending and not stop.is_set():
            done, pending = ray.wait(pending, num_returns=1, timeout=_POLL_S)
            if done:
                yield ray.get(done[0])
    finally:
        for ref in pending:
            ray.cancel(ref)


def _format(value: object) -> object:
    if value is None:
        return ""
    if isinstance(value, float):
        return "nan" if math.isnan(value) else f"{value:.6g}"
    return value


@dataclass(frozen=True)
class CampaignOutcome:
    """How many of the campaign's trials ran, and whether Ctrl-C cut it short."""

    rows: list[dict]
    total: int
    interrupted: bool


def run_campaign(
    trials: list[Trial],
    results_csv: Path,
    executor: str = "process",
    jobs: int | None = None,
    address: str | None = None,
    progress: Callable[[int, int, float], None] | None = None,
) -> CampaignOutcome:
    """Run ``trials``, appending each finished row to ``results_csv`` (flushed at once).

    ``executor``: "process" (all cores by default), "serial" (in this process), "ray".
    Ctrl-C stops scheduling; the rows of finished trials stay in the file.
    """
    jobs = jobs if jobs is not None else os.cpu_count() or 1
    stop = threading.Event()
    if executor == "process":
        results: Generator[dict, None, None] = _process_results(trials, jobs, stop)
    elif executor == "serial":
        results = _serial_results(trials, stop)
    elif executor == "ray":
        results = _ray_results(trials, address, stop)
    else:
        raise UsageError(f"--executor {executor}", "unknown executor", "process, serial or ray")
    rows: list[dict] = []
    began = time.perf_counter()
    with results_csv.open("a", encoding="utf-8", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=RESULT_COLUMNS)
        if handle.tell() == 0:
            writer.writeheader()

        def keep(row: dict) -> None:
            writer.writerow({k: _format(row[k]) for k in RESULT_COLUMNS})
            handle.flush()
            rows.append(row)
            if progress is not None:
                progress(len(rows), len(trials), time.perf_counter() - began)

        with _ctrl_c_stops(stop):
            for row in results:
                keep(row)
    return CampaignOutcome(rows, len(trials), interrupted=len(rows) < len(trials))


def progress_bar(done: int, total: int, elapsed_s: float) -> None:
    """One self-overwriting line on stderr: bar, count, rate, time left."""
    width = 30
    filled = int(width * done / total) if total else width
    rate = done / elapsed_s * 60.0 if elapsed_s > 0 else 0.0
    left = (total - done) / (done / elapsed_s) if done and elapsed_s > 0 else math.nan
    eta = f"{left:4.0f} s left" if math.isfinite(left) else ""
    sys.stderr.write(
        f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} trials, {rate:.0f}/min {eta} "
    )
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def read_results(path: Path) -> list[dict]:
    """The rows of a ``results.csv`` (numbers as floats, success as bool)."""
    rows = []
    with path.open(encoding="utf-8", newline="") as handle:
        for raw in csv.DictReader(handle):
            row: dict = dict(raw)
            row["success"] = raw["success"] == "True"
            for key in (
                "level",
                *METRIC_KEYS,
                *PAPER_RMS_KEYS,
                SWING_DURATION_KEY,
                COMMAND_KEY,
                "wall_s",
            ):
                row[key] = float(raw[key]) if raw[key] not in ("", None) else math.nan
            for key in ("seed", "bars_advanced", "recoveries", "swings"):
                row[key] = int(raw[key])
            rows.append(row)
    return rows
