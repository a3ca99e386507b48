"""A campaign's report: per scenario and controller, success rate and Table IV metrics next
to the paper's numbers (``report.md``), and success rate against perturbation size (PNGs)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from acromonk_bt.atomic import atomic_write
from acromonk_bt.eval.scenarios import (
    PAPER_SUCCESS,
    TABLE_IV_SCENARIOS,
    Scenario,
    compares_to_paper,
    paper_value,
)
from acromonk_bt.eval.trial import COMMAND_KEY, PAPER_RMS_KEYS, SWING_DURATION_KEY
from acromonk_bt.metrics import format_metric, metric_heading

NOMINAL = "nominal_bf"
_NO_LEVEL = ("nominal", "box", "initial_noise")  # families without a size to print
NOMINAL_LEVEL = {"spacing": 0.34}  # where the nominal swing sits on a sweep (0 elsewhere)
# Table IV's order: energy, duration, max |tau|, then the tracking errors
_METRICS = (
    "energy_j",
    "duration_s",
    "max_torque_nm",
    "rms_pos_rad",
    "rms_vel_rad_s",
    "rms_torque_nm",
)
# Table IV's rows: (key, label); the tracking errors as the paper defines them
_TABLE_IV_ROWS = (
    ("max_torque_nm", "max abs torque N m (mean; max)"),
    ("paper_rms_pos_rad", "average RMS error, pos rad"),
    ("paper_rms_vel_rad_s", "average RMS error, vel rad/s"),
    ("paper_rms_torque_nm", "RMS torque error (measured - commanded) N m"),
    ("energy_j", "energy J"),
    ("duration_s", "duration s (the whole trial)"),
    (SWING_DURATION_KEY, "swing duration s (mean per swing node)"),
    ("success", "success"),
)
_TABLE_IV_COLUMNS = (("5x", "5x brachiation"), ("single", "single swing"))


@dataclass(frozen=True)
class Cell:
    """One scenario x controller: trial count, successes, metric means over all trials (and
    the largest measured |tau| and commanded |u| of any trial)."""

    scenario: str
    controller: str
    trials: int
    successes: int
    means: dict[str, float]
    outcomes: dict[str, int]
    max_torque_nm: float = math.nan
    max_command_nm: float = math.nan

    @property
    def success_rate(self) -> float:
        return self.successes / self.trials if self.trials else math.nan


def _mean(values: list[float]) -> float:
    finite = [v for v in values if v is not None and math.isfinite(v)]
    return float(np.mean(finite)) if finite else math.nan


def _max(values: list[float]) -> float:
    finite = [v for v in values if v is not None and math.isfinite(v)]
    return float(np.max(finite)) if finite else math.nan


def summarize(rows: Sequence[dict], scenarios: Sequence[Scenario], controllers: Sequence[str]):
    """Cells in scenario order, for the scenarios and controllers that have rows."""
    cells = []
    for s in scenarios:
        for c in controllers:
            mine = [r for r in rows if r["scenario"] == s.name and r["controller"] == c]
            if not mine:
                continue
            outcomes: dict[str, int] = {}
            for r in mine:
                outcomes[r["outcome"]] = outcomes.get(r["outcome"], 0) + 1
            cells.append(
                Cell(
                    scenario=s.name,
                    controller=c,
                    trials=len(mine),
                    successes=sum(bool(r["success"]) for r in mine),
                    means={
                        k: _mean([r.get(k) for r in mine])
                        for k in (*_METRICS, *PAPER_RMS_KEYS, SWING_DURATION_KEY)
                    },
                    outcomes=outcomes,
                    max_torque_nm=_max([r["max_torque_nm"] for r in mine]),
                    max_command_nm=_max([r.get(COMMAND_KEY) for r in mine]),
                )
            )
    return cells


def _paper(scenario: str, controller: str, key: str) -> str:
    value = paper_value(scenario, controller, key)
    return "" if value is None else f" ({value:g})"


def _sim_value(cell: Cell | None, key: str) -> str:
    if cell is None:
        return "not run"
    if key == "success":
        return f"{cell.successes}/{cell.trials}"
    if key == "max_torque_nm":
        return f"{format_metric(cell.means[key])}; {format_metric(cell.max_torque_nm)}"
    return format_metric(cell.means[key])


def table_iv(cells: Sequence[Cell]) -> list[str]:
    """The paper's Table IV, robot against simulation, per controller that ran either column
    (``TABLE_IV_SCENARIOS``); empty when neither ran."""
    by_key = {(c.scenario, c.controller): c for c in cells}
    columns = {k: TABLE_IV_SCENARIOS[k] for k, _ in _TABLE_IV_COLUMNS}
    controllers = [
        c
        for c in dict.fromkeys(c.controller for c in cells)
        if any((s, c) in by_key for s in columns.values())
    ]
    if not controllers:
        return []
    heading = ["metric", "column"] + [
        f"{c} {side}" for c in controllers for side in ("robot", "sim")
    ]
    lines = [
        "## Table IV: the robot (paper) against the simulation",
        "",
        f"5x brachiation: `{columns['5x']}`; single swing: `{columns['single']}`. Robot "
        "values as the paper gives them (its max torque and tracking errors are of the 5x "
        "run); simulation values are means over the cell's trials (failed ones included). "
        "The tracking errors are the paper's: position and velocity averaged over both "
        "joints against the plan, torque measured against commanded.",
        "",
        "| " + " | ".join(heading) + " |",
        "|" + "---|" * len(heading),
    ]
    for key, label in _TABLE_IV_ROWS:
        for column, column_label in _TABLE_IV_COLUMNS:
            scenario = columns[column]
            row = [label, column_label]
            for controller in controllers:
                robot = paper_value(scenario, controller, key)
                row.append(
                    "-" if robot is None else f"{robot:g}" if isinstance(robot, float) else robot
                )
                row.append(_sim_value(by_key.get((scenario, controller)), key))
            lines.append("| " + " | ".join(row) + " |")
    return lines


def markdown(cells: Sequence[Cell], scenarios: Sequence[Scenario], header: Sequence[str]) -> str:
    """The report text: ``header`` lines, the main table, then the scenario descriptions."""
    by_name = {s.name: s for s in scenarios}
    lines = [*header, ""]
    lines.append(
        "Success: the tree succeeded and, 0.5 s later at zero torque, a hook is seated on the "
        "target bar (simulation ground truth). Metrics are means over all trials of a cell "
        "(failed ones included). Paper values in parentheses (robot, 5 trials; Table IV and "
        "Sec. V)."
    )
    lines.append("")
    columns = ["scenario", "level", "controller", "trials", "success", "paper success"]
    columns += [metric_heading(k).replace("|", "\\|") for k in _METRICS]
    columns += ["max commanded \\|u\\| N m (largest)", "outcomes"]
    lines.append("| " + " | ".join(columns) + " |")
    lines.append("|" + "---|" * len(columns))
    for cell in cells:
        s = by_name[cell.scenario]
        level = f"{s.level:g} {s.unit}".strip() if s.family not in _NO_LEVEL else ""
        outcomes = ", ".join(f"{k} {v}" for k, v in sorted(cell.outcomes.items()))
        paper = compares_to_paper(s)
        row = [
            cell.scenario,
            level,
            cell.controller,
            str(cell.trials),
            f"{cell.successes}/{cell.trials} ({100 * cell.success_rate:.0f} %)",
            PAPER_SUCCESS.get(cell.scenario, {}).get(cell.controller, "") if paper else "",
        ]
        row += [
            format_metric(cell.means[k])
            + (_paper(cell.scenario, cell.controller, k) if paper else "")
            for k in _METRICS
        ]
        row += [format_metric(cell.max_command_nm), outcomes]
        lines.append("| " + " | ".join(row) + " |")
    iv = table_iv([c for c in cells if compares_to_paper(by_name[c.scenario])])
    if iv:
        lines += ["", *iv]
    lines += ["", "## Scenarios", ""]
    for s in scenarios:
        if any(c.scenario == s.name for c in cells):
            kind = "seeded" if s.stochastic else "deterministic: one trial"
            lines.append(f"- `{s.name}` ({s.family}, {kind}): {s.description or s.family}")
    return "\n".join(lines) + "\n"


def write_text(path: Path, text: str) -> None:
    """Write atomically: a temporary file beside ``path``, then a rename."""
    with atomic_write(path) as handle:
        handle.write(text)


def plot_success(cells: Sequence[Cell], scenarios: Sequence[Scenario], out_dir: Path) -> list[Path]:
    """One PNG per swept family: success rate against the perturbation size, per controller."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    by_name = {s.name: s for s in scenarios}
    families: dict[str, list[Cell]] = {}
    for cell in cells:
        families.setdefault(by_name[cell.scenario].family, []).append(cell)
    nominal = {c.controller: c for c in cells if c.scenario == NOMINAL}
    written = []
    for family, members in families.items():
        levels = {by_name[c.scenario].level for c in members}
        if len(levels) < 2:
            continue
        fig, ax = plt.subplots(figsize=(5, 3.2))
        for controller in sorted({c.controller for c in members}):
            points = [
                (by_name[c.scenario].level, c.success_rate)
                for c in members
                if c.controller == controller
            ]
            if controller in nominal:  # the unperturbed swing is the sweep's zero
                points.append((NOMINAL_LEVEL.get(family, 0.0), nominal[controller].success_rate))
            points.sort()
            ax.plot(
                [p[0] for p in points], [100 * p[1] for p in points], marker="o", label=controller
            )
        unit = by_name[members[0].scenario].unit
        ax.set_xlabel(f"{family} ({unit})" if unit else family)
        ax.set_ylabel("success rate (%)")
        ax.set_ylim(-5, 105)
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        path = out_dir / f"success_{family}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        written.append(path)
    return written
