"""Files are written whole or not at all."""

from __future__ import annotations

import stat

import pytest

from acromonk_bt.atomic import FILE_MODE, atomic_write


def test_a_finished_write_replaces_the_file_readable_by_everyone(tmp_path):
    path = tmp_path / "report.json"
    path.write_text("old", encoding="utf-8")
    with atomic_write(path) as handle:
        handle.write("new")
    assert path.read_text(encoding="utf-8") == "new"
    assert stat.S_IMODE(path.stat().st_mode) == FILE_MODE
    assert [p.name for p in tmp_path.iterdir()] == ["report.json"]


def test_a_write_that_raises_leaves_the_old_file_and_no_temporary_one(tmp_path):
    path = tmp_path / "plot.png"
    path.write_bytes(b"old")
    with pytest.raises(RuntimeError), atomic_write(path, binary=True) as handle:
        handle.write(b"half")
        raise RuntimeError("interrupted")
    assert path.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["plot.png"]
