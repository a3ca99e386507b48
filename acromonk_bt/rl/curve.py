"""The learning curve of ``acromonk rl train``: one CSV row per evaluation (the policy's
landings and elbow work on fixed trials, beside TVLQR's on the same trials) and its plot.
numpy and matplotlib only, so a run can be read and plotted without the ``[rl]`` extra."""

from __future__ import annotations

import csv
import math
from dataclasses import asdict, dataclass, fields
from pathlib import Path

from acromonk_bt.atomic import atomic_write
from acromonk_bt.errors import UsageError
from acromonk_bt.rl.landing import LandingSummary

CURVE_CSV = "curve.csv"


@dataclass(frozen=True)
class CurveRow:
    """One evaluation: the policy after ``steps`` environment steps (control ticks)."""

    steps: int
    wall_s: float  # since training started, evaluations included
    steps_per_s: float  # training throughput since the previous row (evaluations excluded)
    checkpoint: str  # the .zip saved at this evaluation, relative to the run directory
    trials: int
    landed: int
    support_seated: int
    collided: int
    energy_landed_j: float
    swing_s_landed: float
    tvlqr_landed: int  # TVLQR on the same trials (the shipped BF plan)
    tvlqr_energy_landed_j: float

    @classmethod
    def of(
        cls,
        steps: int,
        wall_s: float,
        steps_per_s: float,
        checkpoint: str,
        policy: LandingSummary,
        tvlqr: LandingSummary,
    ) -> CurveRow:
        return cls(
            steps=steps,
            wall_s=wall_s,
            steps_per_s=steps_per_s,
            checkpoint=checkpoint,
            trials=policy.trials,
            landed=policy.landed,
            support_seated=policy.support_seated,
            collided=policy.collided,
            energy_landed_j=policy.energy_landed_j,
            swing_s_landed=policy.swing_s_landed,
            tvlqr_landed=tvlqr.landed,
            tvlqr_energy_landed_j=tvlqr.energy_landed_j,
        )


COLUMNS = tuple(f.name for f in fields(CurveRow))
_TYPES = {f.name: {"int": int, "float": float, "str": str}[str(f.type)] for f in fields(CurveRow)}


def write_curve(path: Path, rows: list[CurveRow]) -> None:
    """All rows so far, written atomically (a crash mid-run leaves the previous file)."""
    with atomic_write(path, newline="") as handle:
        writer = csv.DictWriter(handle, COLUMNS)
        writer.writeheader()
        for row in rows:
            writer.writerow(asdict(row))


def read_curve(path: Path) -> list[CurveRow]:
    """The rows of a ``curve.csv``; a one-line UsageError names a bad file, line or value."""
    try:
        with path.open(encoding="utf-8", newline="") as handle:
            reader = csv.DictReader(handle)
            if reader.fieldnames is None or tuple(reader.fieldnames) != COLUMNS:
                raise UsageError(str(path), "not a curve.csv", "give the one rl train wrote")
            rows = []
            for line, record in enumerate(reader, start=2):
                try:
                    rows.append(CurveRow(**{k: _TYPES[k](v) for k, v in record.items()}))
                except (TypeError, ValueError):
                    raise UsageError(f"{path}:{line}", "unreadable row") from None
    except OSError as error:
        raise UsageError(str(path), f"cannot read ({error.strerror})") from None
    if not rows:
        raise UsageError(str(path), "no evaluations yet")
    return rows


def best_row(rows: list[CurveRow]) -> CurveRow:
    """The evaluation that landed most often, then with the least elbow work per landing,
    then the latest (with no landings at all: the most trained policy, not the first)."""

    def key(row: CurveRow) -> tuple[int, float, int]:
        energy = row.energy_landed_j
        return row.landed, -(energy if math.isfinite(energy) else math.inf), row.steps

    return max(rows, key=key)


def plot_curve(rows: list[CurveRow], out: Path, title: str = "") -> None:
    """Landings and elbow work per landed swing against steps, TVLQR dashed (.png)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    steps_m = [r.steps / 1e6 for r in rows]
    figure = Figure(figsize=(7.0, 5.0), layout="constrained")
    FigureCanvasAgg(figure)
    landed_ax, energy_ax = figure.subplots(2, 1, sharex=True)
    landed_ax.plot(steps_m, [100.0 * r.landed / r.trials for r in rows], "o-", label="PPO")
    landed_ax.plot(steps_m, [100.0 * r.tvlqr_landed / r.trials for r in rows], "k--", label="TVLQR")
    landed_ax.set_ylabel(f"landed, % of {rows[-1].trials} trials")
    landed_ax.set_ylim(-5, 105)
    landed_ax.legend(loc="best")
    energy_ax.plot(steps_m, [r.energy_landed_j for r in rows], "o-", label="PPO")
    energy_ax.plot(steps_m, [r.tvlqr_energy_landed_j for r in rows], "k--", label="TVLQR")
    energy_ax.set_ylabel("elbow work per landed swing, J")
    energy_ax.set_xlabel("PPO steps (policy decisions), millions")
    energy_ax.legend(loc="best")
    for ax in (landed_ax, energy_ax):
        ax.grid(True, alpha=0.3)
    if title:
        landed_ax.set_title(title)
    out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_write(out, binary=True) as handle:
        figure.savefig(handle, format="png", dpi=110)
