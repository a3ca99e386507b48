"""``acromonk rl evaluate`` runs without the extra; bad input is a one-line error, exit 2."""

from __future__ import annotations

from pathlib import Path

from acromonk_bt.cli import main


def test_evaluate_prints_the_landing_table(capsys) -> None:
    assert main(["rl", "evaluate", "--trials", "2", "--support", "hook_2"]) == 0
    out = capsys.readouterr().out
    assert "landed" in out and "hook_2" in out


def test_evaluate_rejects_bad_input(tmp_path: Path, capsys) -> None:
    assert main(["rl", "evaluate", "--trials", "0"]) == 2
    assert "--trials 0" in capsys.readouterr().err
    assert main(["rl", "evaluate", str(tmp_path / "none.npz"), "--trials", "1"]) == 2
    err = capsys.readouterr().err
    assert "none.npz" in err and len(err.strip().splitlines()) == 1
