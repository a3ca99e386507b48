"""joints.png drawn by the figure's child process: the same file as drawn in-process, no
file and no child left when the run ends without a figure, a failure in one line, and a
child that died leaves the figure to the parent."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from acromonk_bt.cli import main
from acromonk_bt.viz.figure_worker import FigureError, FigureWorker, JointsData, SwingSpan
from acromonk_bt.viz.figures import write_joints_png

BR = (
    "root: {sequence: {memory: true, children: "
    "[{release: {kind: BR}}, {idle: {duration_s: 0.1}}]}}\n"
)


@pytest.fixture(scope="module")
def data() -> JointsData:
    t = np.arange(600) / 300.0
    x = np.column_stack([np.sin(t), np.cos(t), np.cos(t), -np.sin(t)])
    x_des = np.full_like(x, math.nan)
    x_des[150:450] = x[150:450] + 0.01
    u = 0.5 * np.sin(3.0 * t)
    swings = (SwingSpan("BF", 0.5, 1.5, True), SwingSpan("FB", 1.6, math.nan, False))
    return JointsData(t, x, x_des, u, u + 0.01, u, swings, "failure (timeout)")


def test_the_child_writes_the_figure_drawn_in_process(data, tmp_path):
    here, there = tmp_path / "here.png", tmp_path / "there.png"
    write_joints_png(data, here, "mission")
    FigureWorker().write(data, there, "mission")
    assert there.read_bytes() == here.read_bytes()  # Agg is deterministic: the same pixels
    assert sorted(p.name for p in tmp_path.iterdir()) == ["here.png", "there.png"]


def test_a_closed_worker_writes_nothing_and_ends(tmp_path):
    worker = FigureWorker()
    process = worker._process
    worker.close()
    worker.close()  # idempotent
    assert process is not None and process.returncode is not None
    assert list(tmp_path.iterdir()) == []


def test_a_failure_is_one_line_naming_it(data, tmp_path):
    missing = tmp_path / "no such folder" / "joints.png"
    with pytest.raises(FigureError, match=r"FileNotFoundError: .*no such folder") as caught:
        FigureWorker().write(data, missing)
    assert "\n" not in str(caught.value)


def test_a_dead_child_leaves_the_figure_to_the_parent(data, tmp_path):
    worker = FigureWorker()
    assert worker._process is not None
    worker._process.kill()
    worker._process.wait()
    path = tmp_path / "joints.png"
    worker.write(data, path)
    assert path.stat().st_size > 20_000


def test_a_simulated_run_leaves_matplotlib_to_the_child(tmp_path, monkeypatch):
    """`acromonk run` in a process without matplotlib: the figure comes from the child, and
    the run itself never imports matplotlib (its ~0.3-0.5 s stays off the command's path)."""
    for name in [m for m in sys.modules if m == "matplotlib" or m.startswith("matplotlib.")]:
        monkeypatch.delitem(sys.modules, name)
    written: list[Path] = []
    write = FigureWorker.write

    def spy(self, data, path, title=""):
        write(self, data, path, title)
        written.append(path)

    monkeypatch.setattr(FigureWorker, "write", spy)
    tree = tmp_path / "br.yaml"
    tree.write_text(BR, encoding="utf-8")
    runs = tmp_path / "runs"
    assert main(["run", "--tree", str(tree), "--runs-dir", str(runs), "--no-record"]) == 0
    (folder,) = runs.iterdir()
    assert written == [folder / "joints.png"] and written[0].stat().st_size > 20_000
    assert "matplotlib" not in sys.modules
