"""The learning curve of rl train: curve.csv round trip, the best-checkpoint rule, the plot,
and bad files as one-line errors (numpy and matplotlib only: no extra needed)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from acromonk_bt.cli import main
from acromonk_bt.errors import UsageError
from acromonk_bt.rl.curve import COLUMNS, CurveRow, best_row, read_curve, write_curve
from acromonk_bt.rl.landing import LandingSummary


def _summary(landed: int, energy_j: float) -> LandingSummary:
    return LandingSummary(
        trials=20,
        landed=landed,
        support_seated=landed,
        collided=20 - landed,
        energy_landed_j=energy_j if landed else math.nan,
        swing_s_landed=1.9 if landed else math.nan,
        energy_all_j=energy_j,
        closest_median_rad=0.1,
    )


TVLQR = _summary(20, 2.92)
ROWS = [
    CurveRow.of(0, 1.0, 0.0, "checkpoints/step_000000000.zip", _summary(0, 0.0), TVLQR),
    CurveRow.of(50_000, 120.0, 450.0, "checkpoints/step_000050000.zip", _summary(12, 2.5), TVLQR),
    CurveRow.of(100_000, 240.0, 440.0, "checkpoints/step_000100000.zip", _summary(12, 2.1), TVLQR),
    CurveRow.of(150_000, 360.0, 430.0, "checkpoints/step_000150000.zip", _summary(9, 1.2), TVLQR),
]


def test_curve_round_trips_through_its_csv(tmp_path: Path) -> None:
    path = tmp_path / "curve.csv"
    write_curve(path, ROWS)
    assert path.read_text(encoding="utf-8").splitlines()[0] == ",".join(COLUMNS)
    back = read_curve(path)
    assert back[1:] == ROWS[1:]
    assert math.isnan(back[0].energy_landed_j)  # nothing landed: no energy per landing


def test_best_is_most_landings_then_least_work_per_landing() -> None:
    # 12 landings twice: the cheaper one; 9 landings at 1.2 J does not beat 12
    assert best_row(ROWS) is ROWS[2]
    assert best_row(ROWS[:1]) is ROWS[0]  # nothing landed yet: still a row
    none_landed = [CurveRow.of(n, 1.0, 1.0, "c", _summary(0, 0.0), TVLQR) for n in (0, 5, 9)]
    assert best_row(none_landed) is none_landed[-1]  # then the most trained one


def test_plot_writes_a_png_and_the_command_says_what_it_plotted(tmp_path: Path, capsys) -> None:
    write_curve(tmp_path / "curve.csv", ROWS)
    out = tmp_path / "docs" / "curve.png"
    assert main(["rl", "plot", str(tmp_path / "curve.csv"), "--out", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "4 evaluations, 150000 steps" in capsys.readouterr().out


def test_bad_curve_files_are_one_line_errors(tmp_path: Path, capsys) -> None:
    wrong = tmp_path / "wrong.csv"
    wrong.write_text("a,b\n1,2\n", encoding="utf-8")
    with pytest.raises(UsageError, match=r"not a curve\.csv"):
        read_curve(wrong)
    broken = tmp_path / "broken.csv"
    write_curve(broken, ROWS)
    lines = broken.read_text(encoding="utf-8").splitlines()
    broken.write_text("\n".join([*lines[:2], lines[2].replace("50000", "many", 1)]) + "\n")
    with pytest.raises(UsageError, match=r"broken.csv:3"):
        read_curve(broken)
    out = tmp_path / "p.png"
    assert main(["rl", "plot", str(tmp_path / "none.csv"), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "none.csv" in err and len(err.strip().splitlines()) == 1 and not out.exists()
