"""``acromonk rl evaluate`` runs without the extra; bad input is a one-line error, exit 2."""

from __future__ import annotations

from pathlib import Path

from acromonk_bt.cli import main


def test_evaluate_prints_the_policy_beside_tvlqr_on_the_same_trials(capsys) -> None:
    assert main(["rl", "evaluate", "--trials", "2", "--support", "hook_2"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "energy / tvlqr" in lines[0]
    rows = [line.split() for line in lines[2:]]
    assert [r[0] for r in rows] == ["rl", "tvlqr"] and all(r[1] == "hook_2" for r in rows)
    assert rows[1][4:6] == ["2", "2"]  # TVLQR lands both trials (its energy is the reference)
    assert main(["rl", "evaluate", "--trials", "1", "--against", "none"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 3 and lines[2].split()[0] == "rl"


def test_evaluate_rejects_bad_input(tmp_path: Path, capsys) -> None:
    assert main(["rl", "evaluate", "--trials", "0"]) == 2
    assert "--trials 0" in capsys.readouterr().err
    assert main(["rl", "evaluate", "--start-noise", "-1"]) == 2
    assert "--start-noise -1" in capsys.readouterr().err
    assert main(["rl", "evaluate", str(tmp_path / "none.npz"), "--trials", "1"]) == 2
    err = capsys.readouterr().err
    assert "none.npz" in err and len(err.strip().splitlines()) == 1
