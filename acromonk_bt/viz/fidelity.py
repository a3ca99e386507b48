"""Figures that compare the simulator with the robot: a log replayed, and a hook's mesh
profile over its collision capsules (matplotlib, Agg canvas)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

_LABELS = ("q1 rad", "q2 rad", "dq1 rad/s", "dq2 rad/s")


def replay_figure(
    time_s: np.ndarray,
    logged: np.ndarray,
    replayed: dict[str, np.ndarray],
    title: str,
) -> Figure:
    """Logged q1, q2, dq1, dq2 against one or more replays (label -> (n, 4) states)."""
    fig = Figure(figsize=(10, 6.5))
    FigureCanvasAgg(fig)
    axes = fig.subplots(2, 2, sharex=True)
    for i, a in enumerate(axes.flat):
        a.plot(time_s, logged[:, i], "k-", lw=1.2, label="robot log")
        for (label, states), style in zip(replayed.items(), ("C3-", "C0--", "C2:"), strict=False):
            a.plot(time_s, states[:, i], style, lw=1.0, label=label)
        a.set_ylabel(_LABELS[i])
        a.grid(True, lw=0.3)
    for a in axes[1]:
        a.set_xlabel("time from the release switch, s")
    axes[0, 0].legend(loc="best", fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def hook_profile_figure(
    profile_df: np.ndarray,
    capsules: Sequence[tuple[np.ndarray, float]],
    hand_made: Sequence[tuple[np.ndarray, float]],
    bar_radius_m: float,
    title: str,
    shell_df: np.ndarray | None = None,
) -> Figure:
    """The mesh profile (d, f) over the fitted capsules and the hand-made ones, in mm, with
    the planner's shell points (``shell_df``) over the fitted ones.

    ``capsules`` and ``hand_made`` are (2x2 segment ends, radius) pairs.
    """
    fig = Figure(figsize=(11, 5.5))
    FigureCanvasAgg(fig)
    axes = fig.subplots(1, 2)
    circle = np.linspace(0.0, 2.0 * np.pi, 200)
    for a, chain, name in (
        (axes[0], capsules, "capsules fitted to the mesh"),
        (axes[1], hand_made, "hand-made capsules (the default scene)"),
    ):
        for ends, radius in chain:
            _draw_capsule(a, ends * 1e3, radius * 1e3)
        if shell_df is not None and a is axes[0]:
            a.plot(shell_df[:, 1] * 1e3, -shell_df[:, 0] * 1e3, "r.", ms=2, label="planner shell")
        a.plot(profile_df[:, 1] * 1e3, -profile_df[:, 0] * 1e3, "k-", lw=1.2, label="mesh profile")
        a.plot(
            bar_radius_m * 1e3 * np.cos(circle),
            bar_radius_m * 1e3 * np.sin(circle),
            "-",
            color="saddlebrown",
            lw=1.0,
            label="bar (stick mesh)",
        )
        a.set_aspect("equal")
        a.grid(True, lw=0.3)
        a.set_xlabel("f (forward with the arm hanging), mm")
        a.set_ylabel("-d (up the arm), mm")
        a.set_title(name, fontsize=9)
        a.legend(loc="lower left", fontsize=7)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def _draw_capsule(axes, ends_mm: np.ndarray, radius_mm: float) -> None:
    """A capsule's outline (drawn with d down the page: x = f, y = -d)."""
    (d0, f0), (d1, f1) = ends_mm
    angle = np.arctan2(-(d1 - d0), f1 - f0)
    half = np.linspace(-np.pi / 2, np.pi / 2, 24)
    cap_b = np.column_stack([np.cos(half + angle), np.sin(half + angle)]) * radius_mm
    cap_a = -cap_b
    end_b, end_a = np.array([f1, -d1]), np.array([f0, -d0])
    outline = np.vstack([cap_b + end_b, cap_a + end_a, cap_b[:1] + end_b])
    axes.fill(outline[:, 0], outline[:, 1], color="C0", alpha=0.25, lw=0)
    axes.plot(outline[:, 0], outline[:, 1], "-", color="C0", lw=0.4)


def release_trace_figure(
    robot: Sequence[tuple[str, np.ndarray, np.ndarray, int]],
    scene: Sequence[tuple[str, np.ndarray, np.ndarray, int]],
    threshold_rad_s: float,
    title: str,
) -> Figure:
    """BR's elbow rate and shoulder angle from the torque's onset: the robot's releases
    (thin, black) beside the scene's (coloured); each entry is (label, time s, states (n, 4),
    switch index), the switch marked with a dot."""
    fig = Figure(figsize=(11, 4.5))
    FigureCanvasAgg(fig)
    rate, shoulder = fig.subplots(1, 2, sharex=True)
    for traces, robot_style in ((robot, True), (scene, False)):
        for k, (label, time_s, x, switch) in enumerate(traces):
            style = {"color": "0.35", "lw": 0.8} if robot_style else {"color": f"C{k}", "lw": 1.4}
            rate.plot(time_s, x[:, 3], label=label, **style)
            rate.plot(time_s[switch], x[switch, 3], "o", ms=3, color=style["color"])
            shoulder.plot(time_s, x[:, 0] - x[0, 0], label=label, **style)
            shoulder.plot(time_s[switch], x[switch, 0] - x[0, 0], "o", ms=3, color=style["color"])
    rate.axhline(threshold_rad_s, color="g", ls="-.", lw=0.8, label="switch threshold")
    # up to just past the last switch: after it the swing's controller takes over
    end_s = 1.15 * max(t[s] for _, t, _, s in (*robot, *scene))
    visible = [x[t <= end_s] for _, t, x, _ in (*robot, *scene)]
    top = max(max(x[t <= end_s, 3].max() for _, t, x, _ in robot), 2.0 * threshold_rad_s)
    rate.set_ylim(min(v[:, 3].min() for v in visible) - 0.2, top + 0.3)
    low = min((v[:, 0] - v[0, 0]).min() for v in visible)
    shoulder.set_ylim(low - 0.005, 0.005)
    rate.set_xlim(0.0, end_s)
    rate.set_ylabel("elbow rate dq2, rad/s")
    shoulder.set_ylabel("shoulder q1 - q1 at the onset, rad")
    for a in (rate, shoulder):
        a.set_xlabel("time from the BR torque's onset, s")
        a.grid(True, lw=0.3)
    rate.legend(loc="upper left", fontsize=6)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def torque_prediction_figure(
    swings: Sequence[tuple[str, np.ndarray, np.ndarray, dict[str, np.ndarray]]], title: str
) -> Figure:
    """Per swing (label, time s, measured elbow torque, {model label: predicted}): the
    measured torque against each model's inverse dynamics, one panel per swing."""
    rows = (len(swings) + 2) // 3
    fig = Figure(figsize=(13, 2.6 * rows + 0.6))
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, 3, squeeze=False).ravel()
    for a, (label, time_s, measured, predicted) in zip(axes, swings, strict=False):
        a.plot(time_s - time_s[0], measured, "k-", lw=1.2, label="measured")
        for (name, values), style in zip(predicted.items(), ("C3-", "C0--"), strict=False):
            rms = float(np.sqrt(np.mean((measured - values) ** 2)))
            a.plot(time_s - time_s[0], values, style, lw=1.0, label=f"{name} (RMS {rms:.3f})")
        a.set_title(label, fontsize=9)
        a.set_ylabel("elbow torque N m", fontsize=8)
        a.grid(True, lw=0.3)
        a.legend(loc="best", fontsize=6)
    for a in axes[len(swings) :]:
        a.set_visible(False)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig
