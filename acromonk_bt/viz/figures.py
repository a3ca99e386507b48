"""Report figures from a run's TickLog (matplotlib, Agg canvas: no display needed)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from acromonk_bt.atomic import atomic_write
from acromonk_bt.viz.figure_worker import JointsData

_COLORS = ("tab:blue", "tab:green")
# fixed margins for the 10 x 8 in figure (a layout engine would cost ~0.1 s and another
# draw to find nearly these): room for the y labels, the x label and the title
_JOINTS_MARGINS = {"left": 0.075, "right": 0.985, "bottom": 0.06, "top": 0.95, "hspace": 0.08}
_JOINTS_YLABELS = ("position / rad", "velocity / rad/s", "elbow torque / N m")
_TICKS_AHEAD = 12  # tick artists per axis made with the axes (a 31 s run's axes use 7-9)


def joints_axes() -> tuple[Figure, Sequence[Axes]]:
    """The joints figure before a run's data: canvas, three axes, labels, grids, and the
    tick artists its draw will use (~a third of drawing it). The figure's process makes
    these while the mission flies."""
    fig = Figure(figsize=(10.0, 8.0))
    FigureCanvasAgg(fig)
    axes = fig.subplots(3, 1, sharex=True, gridspec_kw=_JOINTS_MARGINS)
    for ax, label in zip(axes, _JOINTS_YLABELS, strict=True):
        ax.set_ylabel(label)
        ax.grid(True, lw=0.3)
        ax.xaxis.get_major_ticks(_TICKS_AHEAD)
        ax.yaxis.get_major_ticks(_TICKS_AHEAD)
    axes[2].set_xlabel("time / s")
    return fig, axes


def joints_figure(
    data: JointsData, title: str = "", prepared: tuple[Figure, Sequence[Axes]] | None = None
) -> Figure:
    """Positions, velocities and elbow torque against the plan, swings shaded (paper Fig. 6),
    on ``prepared`` (``joints_axes()``) or a new figure."""
    fig, axes = joints_axes() if prepared is None else prepared
    t = data.time_s
    for ax, offset in zip(axes[:2], (0, 2), strict=True):
        for j, color in enumerate(_COLORS):
            i = offset + j
            name = ("q1", "q2", "dq1", "dq2")[i]
            ax.plot(t, data.x[:, i], color=color, lw=1.2, label=f"{name}")
            ax.plot(t, data.x_des[:, i], color=color, lw=1.0, ls="--", label=f"{name} desired")
    ax = axes[2]
    ax.plot(t, data.u_cmd_nm, color="tab:blue", lw=1.2, label="commanded")
    ax.plot(t, data.elbow_torque_nm, color="tab:green", lw=1.0, label="measured")
    ax.plot(t, data.u_des_nm, color="0.4", lw=1.0, ls="--", label="desired")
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
        a.legend(loc="upper right", fontsize=7, ncols=2)
    fig.suptitle(f"{title}: {data.outcome}" if title else data.outcome)
    return fig


def save_figure(fig: Figure, path: Path, dpi: int = 120) -> None:
    """Write ``fig`` as PNG atomically: a temporary file beside ``path``, then a rename."""
    with atomic_write(path, binary=True) as handle:
        # zlib level 1: half the encoding time of the default 6, files ~12 % larger
        fig.savefig(handle, format="png", dpi=dpi, pil_kwargs={"compress_level": 1})


def write_joints_png(
    data: JointsData,
    path: Path,
    title: str = "",
    prepared: tuple[Figure, Sequence[Axes]] | None = None,
) -> None:
    """``joints.png`` of a run (on ``prepared`` axes, see ``joints_figure``)."""
    save_figure(joints_figure(data, title, prepared), path)
