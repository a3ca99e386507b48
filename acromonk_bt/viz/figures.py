"""Report figures from a run's TickLog (matplotlib, Agg canvas: no display needed)."""

from __future__ import annotations

import math
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from acromonk_bt.atomic import atomic_write
from acromonk_bt.runner import RunResult

_COLORS = ("tab:blue", "tab:green")


def joints_figure(result: RunResult, title: str = "") -> Figure:
    """Positions, velocities and elbow torque against the plan, swings shaded (paper Fig. 6)."""
    L, n = result.log, result.log.n
    t0 = float(L.time_s[0]) if n else 0.0
    t = L.time_s[:n] - t0
    fig = Figure(figsize=(10.0, 8.0), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(3, 1, sharex=True)
    for ax, (offset, unit) in zip(axes[:2], ((0, "rad"), (2, "rad/s")), strict=True):
        for j, color in enumerate(_COLORS):
            i = offset + j
            name = ("q1", "q2", "dq1", "dq2")[i]
            ax.plot(t, L.x[:n, i], color=color, lw=1.2, label=f"{name}")
            ax.plot(t, L.x_des[:n, i], color=color, lw=1.0, ls="--", label=f"{name} desired")
        ax.set_ylabel(f"{'position' if offset == 0 else 'velocity'} / {unit}")
    ax = axes[2]
    ax.plot(t, L.u_cmd_nm[:n], color="tab:blue", lw=1.2, label="commanded")
    ax.plot(t, L.elbow_torque_nm[:n], color="tab:green", lw=1.0, label="measured")
    ax.plot(t, L.u_des_nm[:n], color="0.4", lw=1.0, ls="--", label="desired")
    ax.set_ylabel("elbow torque / N m")
    ax.set_xlabel("time / s")
    end_s = float(t[-1]) if n else 0.0
    for record in result.swings:
        start = record.start_time_s - t0
        stop = end_s if math.isnan(record.end_time_s) else record.end_time_s - t0
        for a in axes:
            a.axvspan(start, stop, color="0.85" if record.success else "#f6d5d5", zorder=0)
            a.axvline(start, color="0.5", lw=0.6)
        axes[0].annotate(
            record.behavior,
            xy=(start, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(2, -2),
            textcoords="offset points",
            va="top",
            fontsize=8,
        )
    for a in axes:
        a.grid(True, lw=0.3)
        a.legend(loc="upper right", fontsize=7, ncols=2)
    outcome = f"{result.outcome.value} ({result.message})"
    fig.suptitle(f"{title}: {outcome}" if title else outcome)
    return fig


def save_figure(fig: Figure, path: Path, dpi: int = 120) -> None:
    """Write ``fig`` as PNG atomically: a temporary file beside ``path``, then a rename."""
    with atomic_write(path, binary=True) as handle:
        fig.savefig(handle, format="png", dpi=dpi)


def write_joints_png(result: RunResult, path: Path, title: str = "") -> None:
    """``joints.png`` of a run."""
    save_figure(joints_figure(result, title), path)
