"""Report figures from a run's TickLog (matplotlib, Agg canvas: no display needed)."""

from __future__ import annotations

import math
from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from acromonk_bt.atomic import atomic_write
from acromonk_bt.viz.figure_worker import JointsData

_COLORS = ("tab:blue", "tab:green")
# fixed margins for the 10 x 8 in figure (a layout engine would cost ~0.1 s and another
# draw to find nearly these): room for the y labels, the x label and the title
_JOINTS_MARGINS = {"left": 0.075, "right": 0.985, "bottom": 0.06, "top": 0.95, "hspace": 0.08}


def joints_figure(data: JointsData, title: str = "") -> Figure:
    """Positions, velocities and elbow torque against the plan, swings shaded (paper Fig. 6)."""
    t = data.time_s
    fig = Figure(figsize=(10.0, 8.0))
    FigureCanvasAgg(fig)
    axes = fig.subplots(3, 1, sharex=True, gridspec_kw=_JOINTS_MARGINS)
    for ax, (offset, unit) in zip(axes[:2], ((0, "rad"), (2, "rad/s")), strict=True):
        for j, color in enumerate(_COLORS):
            i = offset + j
            name = ("q1", "q2", "dq1", "dq2")[i]
            ax.plot(t, data.x[:, i], color=color, lw=1.2, label=f"{name}")
            ax.plot(t, data.x_des[:, i], color=color, lw=1.0, ls="--", label=f"{name} desired")
        ax.set_ylabel(f"{'position' if offset == 0 else 'velocity'} / {unit}")
    ax = axes[2]
    ax.plot(t, data.u_cmd_nm, color="tab:blue", lw=1.2, label="commanded")
    ax.plot(t, data.elbow_torque_nm, color="tab:green", lw=1.0, label="measured")
    ax.plot(t, data.u_des_nm, color="0.4", lw=1.0, ls="--", label="desired")
    ax.set_ylabel("elbow torque / N m")
    ax.set_xlabel("time / s")
    end_s = float(t[-1]) if t.size else 0.0
    for swing in data.swings:
        stop = end_s if math.isnan(swing.end_s) else swing.end_s
        for a in axes:
            a.axvspan(swing.start_s, stop, color="0.85" if swing.success else "#f6d5d5", zorder=0)
            a.axvline(swing.start_s, color="0.5", lw=0.6)
        axes[0].annotate(
            swing.behavior,
            xy=(swing.start_s, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(2, -2),
            textcoords="offset points",
            va="top",
            fontsize=8,
        )
    for a in axes:
        a.grid(True, lw=0.3)
        a.legend(loc="upper right", fontsize=7, ncols=2)
    fig.suptitle(f"{title}: {data.outcome}" if title else data.outcome)
    return fig


def save_figure(fig: Figure, path: Path, dpi: int = 120) -> None:
    """Write ``fig`` as PNG atomically: a temporary file beside ``path``, then a rename."""
    with atomic_write(path, binary=True) as handle:
        fig.savefig(handle, format="png", dpi=dpi)


def write_joints_png(data: JointsData, path: Path, title: str = "") -> None:
    """``joints.png`` of a run."""
    save_figure(joints_figure(data, title), path)
