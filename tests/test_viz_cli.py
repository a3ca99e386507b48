"""`acromonk run`'s run folder (recording, joints.png, summary.json), --no-record, --spawn,
and `acromonk view`; nothing lands in the home folder."""

from __future__ import annotations

import json
from datetime import datetime
from pathlib import Path

import numpy as np
import pytest
import rerun as rr
from matplotlib import image
from rerun.chunk import RrdReader
from runner_support import PinnedBackend

from acromonk_bt.behaviors.loader import load_mission
from acromonk_bt.cli import main
from acromonk_bt.commands import view_cmd
from acromonk_bt.estimation import ImuPassThrough
from acromonk_bt.model import RobotModel
from acromonk_bt.runner import Runner
from acromonk_bt.viz import outputs

BR = (
    "root: {sequence: {memory: true, children: "
    "[{release: {kind: BR}}, {idle: {duration_s: 0.1}}]}}\n"
)


@pytest.fixture
def tree(tmp_path) -> Path:
    path = tmp_path / "br.yaml"
    path.write_text(BR, encoding="utf-8")
    return path


def only_run(runs: Path) -> Path:
    folders = list(runs.iterdir())
    assert len(folders) == 1
    return folders[0]


def test_run_writes_recording_figure_and_summary(tmp_path, tree, capsys, monkeypatch):
    home = tmp_path / "home"
    home.mkdir()
    monkeypatch.setenv("HOME", str(home))
    runs, report = tmp_path / "runs", tmp_path / "report.json"
    assert main(["run", "--tree", str(tree), "--runs-dir", str(runs), "--json", str(report)]) == 0
    folder = only_run(runs)
    assert sorted(p.name for p in folder.iterdir()) == [
        "joints.png",
        "recording.rrd",
        "summary.json",
    ]
    out = capsys.readouterr().out
    assert f"recording: {folder / 'recording.rrd'}" in out
    summary = json.loads((folder / "summary.json").read_text(encoding="utf-8"))
    assert summary == json.loads(report.read_text(encoding="utf-8"))
    png = folder / "joints.png"
    assert png.stat().st_size > 20_000
    pixels = image.imread(png)
    assert pixels.shape[0] > 500 and pixels.shape[1] > 800
    assert np.unique(pixels.reshape(-1, pixels.shape[-1]), axis=0).shape[0] > 50  # curves
    # the recording as `acromonk view --stats` sees it: one row per tick on both timelines
    rows = view_cmd.entity_rows(folder / "recording.rrd")
    ticks = rows["/tree"][0]
    assert ticks > 0.15 * 300  # BR (>= 0.05 s) and the 0.1 s idle at 300 Hz
    for entity in ("/world/robot/arm_1", "/world/truth/hook_1", "/joints/q1/measured"):
        assert rows[entity] == (ticks, ("sim_time", "tick"))
    assert RrdReader(folder / "recording.rrd").blueprints()  # the viewer's layout comes along
    assert main(["view", str(folder), "--stats"]) == 0
    assert "/joints/q1/measured" in capsys.readouterr().out
    assert list(home.iterdir()) == []  # rerun and matplotlib kept out of $HOME
    assert not list(folder.glob(".*"))  # no temporary files left


def test_no_record_writes_no_recording(tmp_path, tree):
    runs = tmp_path / "runs"
    assert main(["run", "--tree", str(tree), "--runs-dir", str(runs), "--no-record"]) == 0
    assert sorted(p.name for p in only_run(runs).iterdir()) == ["joints.png", "summary.json"]
    assert not list(runs.rglob("*.rrd"))


def test_spawn_streams_to_the_viewer_and_still_saves(tmp_path, tree, monkeypatch):
    """The viewer is replaced by a second file: what it receives is the whole run."""
    spawned: list[dict] = []
    live = tmp_path / "live.rrd"
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setattr(rr, "spawn", lambda **kwargs: spawned.append(kwargs))
    monkeypatch.setattr(rr, "GrpcSink", lambda: rr.FileSink(live))
    runs = tmp_path / "runs"
    assert main(["run", "--tree", str(tree), "--runs-dir", str(runs), "--spawn"]) == 0
    assert len(spawned) == 1 and Path(spawned[0]["executable_path"]).is_file()
    assert spawned[0]["connect"] is False
    saved = view_cmd.entity_rows(only_run(runs) / "recording.rrd")
    assert view_cmd.entity_rows(live) == saved


def test_spawn_without_a_display_is_a_usage_error(tmp_path, tree, monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(outputs.sys, "platform", "linux")
    runs = tmp_path / "runs"
    assert main(["run", "--tree", str(tree), "--runs-dir", str(runs), "--spawn"]) == 2
    assert "no display for the rerun viewer" in capsys.readouterr().err
    assert not runs.exists()  # nothing half-made


def test_view_opens_the_viewer_on_the_recording(tmp_path, tree, monkeypatch):
    runs = tmp_path / "runs"
    assert main(["run", "--tree", str(tree), "--runs-dir", str(runs)]) == 0
    calls: list[list[str]] = []
    monkeypatch.setattr(view_cmd.subprocess, "call", lambda argv: calls.append(argv) or 0)
    assert main(["view", str(only_run(runs))]) == 0
    assert calls == [[str(outputs.viewer_executable()), str(only_run(runs) / "recording.rrd")]]


def test_bad_paths_are_usage_errors(tmp_path, tree, capsys):
    junk = tmp_path / "junk.rrd"
    junk.write_text("not a recording", encoding="utf-8")
    assert main(["view", str(junk)]) == 2
    assert main(["view", str(tmp_path / "nowhere.rrd")]) == 2
    assert main(["view", str(tmp_path)]) == 2  # a folder without recording.rrd
    err = capsys.readouterr().err
    assert "not a readable rerun recording" in err and "no such recording" in err
    assert main(["run", "--tree", str(tree), "--runs-dir", str(junk)]) == 2
    assert "is not a folder" in capsys.readouterr().err


def test_runs_get_distinct_folders(tmp_path):
    now = datetime(2026, 1, 2, 3, 4, 5)
    first = outputs.new_run_folder(tmp_path, now)
    second = outputs.new_run_folder(tmp_path, now)
    assert (first.name, second.name) == ("20260102-030405", "20260102-030405-1")


def test_runs_dir_defaults_to_the_environment(tmp_path, tree, monkeypatch):
    monkeypatch.setenv(outputs.RUNS_DIR_ENV, str(tmp_path / "elsewhere"))
    monkeypatch.chdir(tmp_path)
    assert main(["run", "--tree", str(tree), "--no-record"]) == 0
    assert (only_run(tmp_path / "elsewhere") / "summary.json").is_file()
    assert not (tmp_path / "runs").exists()


def test_a_real_robot_run_is_on_the_time_timeline_without_truth(tmp_path, tree):
    model, mission = RobotModel(), load_mission(tree)
    backend = PinnedBackend(model, mission.ladder)  # not the sim: no ground truth
    run = outputs.RunOutputs.create(tmp_path / "runs", simulated=False)
    recorder = run.recorder(backend)
    assert recorder is not None and recorder.truth is None
    result = Runner(mission, backend, ImuPassThrough(model), model, recorder=recorder).run()
    run.finish(result, "pinned")
    rows = view_cmd.entity_rows(run.recording)
    assert rows["/joints/q1/measured"] == (result.ticks, ("tick", "time"))
    assert not any(entity.startswith("/world/truth") for entity in rows)
