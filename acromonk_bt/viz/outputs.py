"""What ``acromonk run`` leaves behind: ``<runs-dir>/<timestamp>/`` with ``recording.rrd``
(unless ``--no-record``), ``joints.png`` and ``summary.json``; ``--spawn`` streams live too.

rerun, matplotlib and the recorder are imported when a run needs them, so that building
the CLI's parser stays fast.
"""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from typing import TYPE_CHECKING

from acromonk_bt.errors import UsageError

if TYPE_CHECKING:
    import rerun as rr

    from acromonk_bt.runner import RunResult
    from acromonk_bt.viz.figure_worker import FigureWorker
    from acromonk_bt.viz.recorder import Recorder

RUNS_DIR_ENV = "ACROMONK_RUNS_DIR"  # default of --runs-dir when set (e.g. by a test harness)
RECORDING_NAME, JOINTS_NAME, SUMMARY_NAME = "recording.rrd", "joints.png", "summary.json"
APPLICATION_ID = "acromonk_bt"


def viewer_executable() -> Path:
    """The rerun viewer shipped with rerun-sdk (``rerun_cli``), found without ``$PATH``."""
    import rerun_cli

    suffix = ".exe" if sys.platform.startswith("win") else ""
    path = Path(rerun_cli.__file__).with_name("rerun" + suffix)
    if not path.is_file():
        raise UsageError("rerun viewer", f"not found at {path}", "pip install rerun-sdk")
    return path


def check_display() -> None:
    """On Linux the viewer needs X11 or Wayland; without one it dies and the stream waits."""
    has_display = any(os.environ.get(v) for v in ("DISPLAY", "WAYLAND_DISPLAY"))
    if sys.platform.startswith("linux") and not has_display:
        raise UsageError(
            "--spawn",
            "no display for the rerun viewer (DISPLAY and WAYLAND_DISPLAY are unset)",
            "run without --spawn and open the recording later with acromonk view",
        )


def add_output_arguments(parser: argparse.ArgumentParser) -> None:
    """``--runs-dir``, ``--spawn`` and ``--no-record``."""
    parser.add_argument(
        "--runs-dir",
        type=Path,
        default=Path(os.environ.get(RUNS_DIR_ENV, "runs")),
        metavar="DIR",
        help=f"where each run gets its <timestamp>/ folder (default: ./runs, or ${RUNS_DIR_ENV})",
    )
    parser.add_argument(
        "--spawn", action="store_true", help="open the rerun viewer and stream the run live"
    )
    parser.add_argument(
        "--no-record", action="store_true", help="write no recording.rrd (figures and summary only)"
    )


def new_run_folder(runs_dir: Path, now: datetime | None = None) -> Path:
    """Create ``runs_dir/<YYYYmmdd-HHMMSS>[-N]`` (a new folder, never one already there)."""
    if runs_dir.exists() and not runs_dir.is_dir():
        raise UsageError(f"--runs-dir {runs_dir}", "is not a folder", "pass a folder path")
    try:
        runs_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"--runs-dir {runs_dir}", f"cannot create it ({exc.strerror})") from None
    stamp = (now or datetime.now()).strftime("%Y%m%d-%H%M%S")
    for n in range(1000):
        folder = runs_dir / (stamp if n == 0 else f"{stamp}-{n}")
        try:
            folder.mkdir()
            return folder
        except FileExistsError:
            continue
    raise UsageError(f"--runs-dir {runs_dir}", f"1000 runs named {stamp} already")


@dataclass
class RunOutputs:
    """One run's folder and, when recording or spawning, its rerun stream."""

    folder: Path
    stream: rr.RecordingStream | None
    recording: Path | None
    timeline: str = "sim_time"
    live: bool = False  # a viewer watches the run as it happens
    figure_worker: FigureWorker | None = None  # started by ``prepare_figures``

    @classmethod
    def create(
        cls, runs_dir: Path, record: bool = True, spawn: bool = False, simulated: bool = True
    ) -> RunOutputs:
        """Make the folder and open the stream's sinks (file and/or live viewer). The clock's
        timeline is ``sim_time`` in simulation, ``time`` (the backend's wall clock) otherwise."""
        if spawn:
            check_display()
        folder = new_run_folder(runs_dir)
        timeline = "sim_time" if simulated else "time"
        if not (record or spawn):
            return cls(folder, None, None, timeline, spawn)
        import rerun as rr  # ~1 s to import: only for a run that records or streams

        from acromonk_bt.viz.blueprint import run_blueprint

        stream = rr.RecordingStream(APPLICATION_ID, recording_id=folder.name)
        recording = folder / RECORDING_NAME if record else None
        blueprint = run_blueprint(timeline, with_truth=simulated)
        if spawn:
            rr.spawn(connect=False, executable_path=str(viewer_executable()), recording=stream)
            sinks: list = [rr.GrpcSink()]
            if recording is not None:
                sinks.append(rr.FileSink(recording))
            stream.set_sinks(*sinks, default_blueprint=blueprint)
        else:
            stream.save(recording, default_blueprint=blueprint)
        return cls(folder, stream, recording, timeline, spawn)

    def recorder(self, backend: object) -> Recorder | None:
        """The runner's recorder; with simulation truth when ``backend`` is the sim.

        On hardware with no live viewer the ticks are sent after the run: rerun's encoding
        holds the GIL the control loop's threads share, for milliseconds at a time (measured
        on the virtual robot beside two CPU burners: ticks up to 24 ms late while it
        streamed every 0.25 s, under 1 ms without it).
        """
        if self.stream is None:
            return None
        from acromonk_bt.sim.backend import SimBackend
        from acromonk_bt.viz.recorder import Recorder
        from acromonk_bt.viz.truth import SimTruth

        truth = SimTruth(backend) if isinstance(backend, SimBackend) else None
        simulated = self.timeline == "sim_time"
        flush_period_s = 0.25 if simulated or self.live else None
        return Recorder(self.stream, self.timeline, truth, flush_period_s)

    def prepare_figures(self) -> None:
        """Call as the mission starts: in simulation a child process imports matplotlib
        while the mission flies (``figure_worker``), so that after the run only the drawing
        is left. On hardware the figure is drawn after the run in this process: nothing
        else starts beside the control loop. Nor when this process has matplotlib already
        (a notebook, a test session): its import is then no cost of the run."""
        if (
            self.timeline == "sim_time"
            and self.figure_worker is None
            and "matplotlib" not in sys.modules
        ):
            from acromonk_bt.viz.figure_worker import FigureWorker

            self.figure_worker = FigureWorker()

    def finish(self, result: RunResult, title: str) -> None:
        """Close the stream, write ``joints.png`` and say where everything is."""
        from acromonk_bt.viz.figure_worker import JointsData

        if self.stream is not None:
            self.stream.disconnect()
        data, path = JointsData.of(result), self.folder / JOINTS_NAME
        worker, self.figure_worker = self.figure_worker, None
        if worker is not None:
            worker.write(data, path, title)
        else:
            from acromonk_bt.viz.figures import write_joints_png

            write_joints_png(data, path, title)
        if self.recording is not None:
            print(f"recording: {self.recording} (open with: acromonk view {self.recording})")
        print(f"figures and summary: {self.folder / JOINTS_NAME}, {self.folder / SUMMARY_NAME}")

    def close(self) -> None:
        """End the figure's process of a run that did not get to ``finish``. Idempotent."""
        worker, self.figure_worker = self.figure_worker, None
        if worker is not None:
            worker.close()
